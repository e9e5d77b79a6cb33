// End-to-end: pbdvr simulate on good and bad trajectories.

#include <gtest/gtest.h>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

std::string Trajectory(double x_far) {
  std::string w;
  for (int k = 0; k <= 10; ++k) {
    const double x = k == 7 ? x_far : 0.5;
    w += std::string(k ? "," : "") + "{\"t\":" + std::to_string(0.2 * k) +
         ",\"x\":" + std::to_string(x) + ",\"y\":" + std::to_string(-0.2 + 0.04 * k) +
         ",\"z\":0.3}";
  }
  return "{\"frame\":\"world\",\"units\":\"m\",\"waypoints\":[" + w + "]}";
}

TEST(RobotCli, SimulatePassesAndWritesJoints) {
  TempDir d;
  WriteText(d.Path("traj.json"), Trajectory(0.5));
  const auto r =
      RunPbdvr({"simulate", d.Path("traj.json"), "--robot", "puma560", "-o", d.Path("sim")});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("pass"), std::string::npos);
  const std::string csv = ReadText(d.Path("sim/joints.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,waist,shoulder,elbow,wrist1,wrist2,flange");
  EXPECT_TRUE(Exists(d.Path("sim/verdict.json")));
}

TEST(RobotCli, SimulateFailsNamingTheStep) {
  TempDir d;
  WriteText(d.Path("traj.json"), Trajectory(3.0));
  const auto r = RunPbdvr({"simulate", d.Path("traj.json"), "-o", d.Path("sim")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("waypoint 7"), std::string::npos) << r.out;
  EXPECT_TRUE(Exists(d.Path("sim/verdict.json")));  // the verdict is the output of a failed check
}

TEST(RobotCli, BadInputs) {
  TempDir d;
  WriteText(d.Path("traj.json"), Trajectory(0.5));
  WriteText(d.Path("bad.json"), "{\"waypoints\": [{\"t\": 0, \"x\": 1}]}");
  WriteText(d.Path("junk.json"), "not json");
  auto r = RunPbdvr({"simulate", d.Path("traj.json"), "--robot", "r2d2", "-o", d.Path("o")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("unknown robot 'r2d2'"), std::string::npos) << r.err;
  r = RunPbdvr({"simulate", d.Path("bad.json"), "-o", d.Path("o")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("waypoints[0]: missing key"), std::string::npos) << r.err;
  r = RunPbdvr({"simulate", d.Path("junk.json"), "-o", d.Path("o")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not valid JSON"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(d.Path("o")));
}

}  // namespace
}  // namespace pbdvr::testing
