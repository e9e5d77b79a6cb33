#include "pbdvr/robot/sim/program_sim.h"

#include <cmath>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/robot/arm/kinematics.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/task/program.h"
#include "testing/scenes.h"

namespace pbdvr::robot {
namespace {

using testing::At;

// A 2 m table at z = 0 in front of a Puma standing at the origin; boxes a and b 5 cm wide.
scene::Scene TinyScene() {
  const Eigen::Vector3d cube(0.05, 0.05, 0.05);
  return testing::MakeScene(
      "tiny", {testing::Table(0.0, 2.0, 2.0), testing::Box("a", cube, {0.5, -0.1, 0.025}),
               testing::Box("b", cube, {0.5, 0.1, 0.025})});
}

// Task 1: a onto the table at (0.4, -0.25), turned by 30 deg; task 2: b onto a.
std::vector<task::HighLevelTask> TwoTasks() {
  task::HighLevelTask t1;
  t1.type = task::TaskType::kPickAndPlaceOnTable;
  t1.object = "a";
  t1.pick_pose = At(0.5, -0.1, 0.025);
  t1.place_pose = At(0.4, -0.25, 0.025, M_PI / 6);
  task::HighLevelTask t2;
  t2.type = task::TaskType::kPickAndPlaceOnObj;
  t2.object = "b";
  t2.target = "a";
  t2.pick_pose = At(0.5, 0.1, 0.025);
  t2.target_from_object = At(0, 0, 0.05);
  return {t1, t2};
}

TaskProgram Program(const scene::Scene& s, const std::vector<task::HighLevelTask>& tasks) {
  const task::Program p = task::GenerateProgram({}, tasks, {}, s);
  return ReadTaskProgram(task::ProgramToJson(p), "p.json");
}

ProgramSimulationResult RunSim(const scene::Scene& s, const TaskProgram& p,
                               ProgramSimOptions options = {}) {
  return SimulateProgram(options, {}, LoadRobotModel("puma560"), p, s);
}

TEST(TrapezoidProfile, MatchesTheAnalyticLaw) {
  // 0.5 m at 0.1 m/s, 0.5 m/s^2: 0.2 s ramps of 0.01 m and 4.8 s cruise.
  const TrapezoidProfile trap{0.5, 0.1, 0.5};
  EXPECT_NEAR(trap.Duration(), 5.2, 1e-12);
  EXPECT_NEAR(trap.Position(0.1), 0.0025, 1e-12);
  EXPECT_NEAR(trap.Position(0.2), 0.01, 1e-12);
  EXPECT_NEAR(trap.Position(2.6), 0.25, 1e-12);
  EXPECT_NEAR(trap.Position(5.1), 0.5 - 0.0025, 1e-12);
  EXPECT_EQ(trap.Position(9.0), 0.5);
  // Too short to cruise: a triangle with peak sqrt(a L).
  const TrapezoidProfile tri{0.01, 0.1, 0.5};
  EXPECT_NEAR(tri.Duration(), 2.0 * std::sqrt(0.01 / 0.5), 1e-12);
  EXPECT_NEAR(tri.Position(tri.Duration() / 2), 0.005, 1e-12);
  // Speed and acceleration by finite differences stay within the limits.
  for (const auto& p : {trap, tri}) {
    const double h = 1e-4;
    for (double t = h; t < p.Duration() - h; t += 0.01) {
      const double v = (p.Position(t + h) - p.Position(t - h)) / (2 * h);
      const double a = (p.Position(t + h) - 2 * p.Position(t) + p.Position(t - h)) / (h * h);
      EXPECT_LE(v, p.speed + 1e-6);
      EXPECT_LE(std::abs(a), p.accel * 1.01 + 1e-6);
    }
  }
}

TEST(ProgramSim, TwoTaskProgramPassesAndMovesTheObjects) {
  const scene::Scene s = TinyScene();
  const auto r = RunSim(s, Program(s, TwoTasks()));
  ASSERT_TRUE(r.passed) << r.failing_step;
  ASSERT_EQ(r.steps.size(), 20u);
  // a on the table at the place, turned 30 deg (yaw before release); b on top of a.
  const Eigen::Isometry3d a = r.final_poses.at("a");
  EXPECT_LT((a.translation() - Eigen::Vector3d(0.4, -0.25, 0.025)).norm(), 1e-9);
  EXPECT_NEAR(scene::Yaw(a), M_PI / 6, 1e-9);
  EXPECT_LT((r.final_poses.at("b").translation() - Eigen::Vector3d(0.4, -0.25, 0.075)).norm(),
            1e-9);
  // The joints reproduce the tool poses (forward kinematics, independent of the IK).
  for (size_t k = 0; k < r.waypoints.size(); ++k) {
    const Eigen::Isometry3d tool = r.world_from_base * ForwardKinematics(r.model, r.motion.q[k]);
    EXPECT_LT((tool.translation() - r.waypoints[k].position_m).norm(), 1e-3) << k;
  }
  // Move_z(z_i) of task 1 descends from the start (TOP, 0.25 m) to the centre of a (0.025 m)
  // by the trapezoid law.
  const auto& descend = r.steps[1];
  EXPECT_EQ(descend.Name(), "task 1 step 2 Move_z(z_i)");
  EXPECT_NEAR(descend.t_end_s - descend.t_start_s, (TrapezoidProfile{0.225, 0.1, 0.5}).Duration(),
              1e-9);
  // The carried box touches the table at the pick and at the place (contact, not collision).
  EXPECT_NEAR(r.steps[4].carried_clearance_m, 0.0, 1e-3);  // task 1 Move_z(TOP) from the table
  EXPECT_EQ(r.carried[r.steps[5].first_waypoint], "a");
  EXPECT_EQ(r.carried[r.steps[8].first_waypoint], "");
}

TEST(ProgramSim, PlaceInsideAnObstacleFailsAtTheDescent) {
  scene::Scene s = TinyScene();
  // A 10 cm block where a is to be placed; lower than the transport plane.
  s.objects.push_back(
      testing::Box("block", {0.1, 0.1, 0.1}, {0.4, -0.25, 0.05}, scene::Role::kObstacle));
  const auto r = RunSim(s, Program(s, TwoTasks()));
  ASSERT_FALSE(r.passed);
  EXPECT_EQ(r.failing_step.rfind("task 1 step 7 Move_z(TABLE): ", 0), 0u) << r.failing_step;
  EXPECT_NE(r.failing_step.find("carried 'a' collides with 'block'"), std::string::npos)
      << r.failing_step;
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(r.steps[static_cast<size_t>(i)].passed()) << i;
}

TEST(ProgramSim, AttachWithTheToolAwayFromTheObjectFails) {
  const scene::Scene s = TinyScene();
  TaskProgram p = Program(s, TwoTasks());
  p.tasks[0].basic[0].x_m += 0.03;  // Move_xy 3 cm beside a
  const auto r = RunSim(s, p);
  ASSERT_FALSE(r.passed);
  EXPECT_EQ(r.failing_step.rfind("task 1 step 4 AttachObj: ", 0), 0u) << r.failing_step;
  EXPECT_NE(r.failing_step.find("0.0300 m from the centre of 'a'"), std::string::npos)
      << r.failing_step;
  // Within the tolerance the attach succeeds.
  p.tasks[0].basic[0].x_m -= 0.027;
  EXPECT_TRUE(RunSim(s, p).steps[3].passed());
}

TEST(ProgramSim, CarriedObjectHittingAnObstacleInTransportIsDetected) {
  scene::Scene s = TinyScene();
  // A pillar on the way from a's pick to its place whose top is 1.5 cm above the transport
  // plane of a's bottom (TOP = 0.25 m) but below the arm.
  s.objects.push_back(
      testing::Box("pillar", {0.03, 0.03, 0.265}, {0.45, -0.175, 0.1325}, scene::Role::kObstacle));
  const auto r = RunSim(s, Program(s, TwoTasks()));
  ASSERT_FALSE(r.passed);
  EXPECT_EQ(r.failing_step.rfind("task 1 step 6 Move_xy(x_f, y_f): ", 0), 0u) << r.failing_step;
  // The gripper (3 cm radius) meets the pillar a moment before the 5 cm box does.
  EXPECT_NE(r.failing_step.find("collides with 'pillar'"), std::string::npos) << r.failing_step;
  EXPECT_LT(r.steps[5].carried_clearance_m, -0.01);
  EXPECT_GT(r.steps[4].carried_clearance_m, -0.002);  // lifting off the table: contact only
  // Without collision checks the same program passes (the pillar is the only problem).
  SimulateOptions no_collisions;
  no_collisions.check_collisions = false;
  EXPECT_TRUE(
      SimulateProgram({}, no_collisions, LoadRobotModel("puma560"), Program(s, TwoTasks()), s)
          .passed);
}

TEST(ProgramSim, UnreachablePlaceIsNamed) {
  scene::Scene s = TinyScene();
  auto tasks = TwoTasks();
  tasks[0].place_pose = At(1.6, -0.25, 0.025);
  const auto r = RunSim(s, Program(s, tasks));
  ASSERT_FALSE(r.passed);
  EXPECT_EQ(r.failing_step.rfind("task 1 step 6 Move_xy(x_f, y_f): ", 0), 0u) << r.failing_step;
  EXPECT_NE(r.failing_step.find("unreachable"), std::string::npos) << r.failing_step;
}

TEST(ProgramSim, ThesisSceneWithPegInHoleRunsAtTheDocumentedPlacement) {
  const std::string path = WorkspaceScenePath("ch3-exp2");
  ASSERT_FALSE(path.empty());
  EXPECT_TRUE(WorkspaceScenePath("no-such-scene").empty());
  const scene::Scene s = scene::ReadScene(path);
  task::HighLevelTask peg;
  peg.type = task::TaskType::kPegInHole;
  peg.object = "cylinder";
  peg.target = "container";
  task::HighLevelTask stack;
  stack.type = task::TaskType::kPickAndPlaceOnObj;
  stack.object = "blue_box";
  stack.target = "yellow_box";
  stack.target_from_object = At(0, 0, 0.05);
  const TaskProgram p = Program(s, {peg, stack});
  ASSERT_EQ(p.workspace, "ch3-exp2");
  ProgramSimOptions at_thesis_base;
  at_thesis_base.placement = BasePlacement::kThesis;
  const auto r = RunSim(s, p, at_thesis_base);
  EXPECT_TRUE(r.passed) << r.failing_step;
  EXPECT_TRUE(r.world_from_base.isApprox(ThesisBasePlacement()));
  // The peg ends on the hole axis, its bottom insertion_depth_m below the container's top.
  const scene::SceneObject& c = s.Require("container", "test");
  const Eigen::Vector3d peg_at = r.final_poses.at("cylinder").translation();
  EXPECT_LT((peg_at.head<2>() - c.world_from_object.translation().head<2>()).norm(), 1e-9);
  EXPECT_NEAR(peg_at.z() - s.Require("cylinder", "test").HalfHeight(),
              c.world_from_object.translation().z() + c.HalfHeight() - 0.03, 1e-9);
  // At the base options (all 0) the robot stands at the world origin, under the table.
  EXPECT_FALSE(RunSim(s, p).passed);
}

TEST(ProgramSim, BadProgramsThrowNamingTheField) {
  const scene::Scene s = TinyScene();
  Json j = task::ProgramToJson(task::GenerateProgram({}, TwoTasks(), {}, s));
  // The program names an object the simulation scene lacks.
  scene::Scene without_b = s;
  without_b.objects.pop_back();
  try {
    RunSim(without_b, ReadTaskProgram(j, "p.json"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown object 'b'"), std::string::npos) << e.what();
  }
  Json bad = j;
  bad["tasks"][1]["basic_tasks"][6].erase("z_m");
  try {
    ReadTaskProgram(bad, "p.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("p.json: tasks[1].basic_tasks[6]"), std::string::npos)
        << e.what();
  }
  bad = j;
  bad["tasks"][0]["basic_tasks"][0]["op"] = "Jump";
  EXPECT_THROW(ReadTaskProgram(bad, "p.json"), Error);
  bad = j;
  bad["format"] = "something-else";
  EXPECT_FALSE(IsTaskProgram(bad));
  EXPECT_THROW(ReadTaskProgram(bad, "p.json"), Error);
}

}  // namespace
}  // namespace pbdvr::robot
