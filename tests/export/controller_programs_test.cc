// The controller programs of a simulated joint trajectory: every file is the text of its format
// function, and a trajectory the robot cannot follow leaves no file at all.

#include "pbdvr/export/controller_programs.h"

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/robot/arm/model.h"
#include "testing/temp_dir.h"

namespace pbdvr::exporter {
namespace {

using testing::ReadText;
using testing::TempDir;

// A slow sweep of every joint by 0.1 rad over 2 s: well inside any Puma 560 limit.
robot::SimulationResult SlowSweep(const robot::RobotModel& model) {
  robot::SimulationResult sim;
  for (int k = 0; k <= 20; ++k) {
    sim.t_s.push_back(0.1 * k);
    sim.q.push_back(Eigen::VectorXd::Constant(static_cast<int>(model.joints.size()),
                                              0.1 * std::sin(M_PI * k / 20.0)));
  }
  return sim;
}

TEST(ControllerPrograms, EveryFormatIsItsFunctionsText) {
  const TempDir dir;
  const robot::RobotModel model = robot::LoadRobotModel("puma560");
  const auto sim = SlowSweep(model);
  const ControllerExportOptions o;
  const std::string json = dir.Path("t.json");
  const auto check = WriteControllerPrograms(
      {ControllerFormat::kRos2Yaml, ControllerFormat::kUrScript, ControllerFormat::kCsvJoints}, o,
      model, sim, json);
  const JointTrajectoryData jt = FromSimulation(model, sim);
  ASSERT_EQ(jt.joint_names.size(), model.joints.size());
  EXPECT_EQ(jt.q.size(), sim.q.size());
  EXPECT_EQ(ReadText(ControllerProgramPath(json, ControllerFormat::kRos2Yaml)),
            Ros2JointTrajectoryYaml(o, jt));
  EXPECT_EQ(ReadText(ControllerProgramPath(json, ControllerFormat::kUrScript)),
            UrScriptProgram(o, model.name, jt));
  EXPECT_EQ(ReadText(ControllerProgramPath(json, ControllerFormat::kCsvJoints)), JointsCsv(jt));
  EXPECT_EQ(check.summary, CheckJointTrajectory(o, model, jt).summary);
  EXPECT_FALSE(check.summary.empty());
}

TEST(ControllerPrograms, NothingIsWrittenForATrajectoryTheRobotCannotFollow) {
  const TempDir dir;
  const robot::RobotModel model = robot::LoadRobotModel("puma560");
  const std::vector<ControllerFormat> all = {
      ControllerFormat::kRos2Yaml, ControllerFormat::kUrScript, ControllerFormat::kCsvJoints};
  auto failed = SlowSweep(model);
  failed.passed = false;
  failed.failing_step = "waypoint 3 at 0.3 s";
  EXPECT_THROW(WriteControllerPrograms(all, {}, model, failed, dir.Path("t.json")), Error);

  // Joint 1 jumps by 3 rad in 0.1 s: over its speed limit, found before any file is made.
  auto fast = SlowSweep(model);
  fast.q[10][0] += 3.0;
  EXPECT_THROW(WriteControllerPrograms(all, {}, model, fast, dir.Path("t.json")), Error);
  EXPECT_TRUE(std::filesystem::is_empty(dir.dir()));

  // No format asked: nothing checked, nothing written, even for a failed simulation.
  EXPECT_TRUE(WriteControllerPrograms({}, {}, model, failed, dir.Path("t.json")).summary.empty());
  EXPECT_TRUE(std::filesystem::is_empty(dir.dir()));
}

}  // namespace
}  // namespace pbdvr::exporter
