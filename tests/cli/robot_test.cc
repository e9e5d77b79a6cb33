// End-to-end: pbdvr simulate on good and bad trajectories.

#include <algorithm>
#include <string>
#include <utility>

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

// A 2 m table at z = 0 with boxes a and b (5 cm) in front of a Puma at the origin, plus extra
// objects given as JSON.
std::string TinyScene(const std::string& extra = "") {
  auto box = [](const std::string& name, const std::string& role, double x, double y, double z,
                double sx, double sy, double sz) {
    return "{\"name\":\"" + name + "\",\"role\":\"" + role +
           "\",\"shape\":\"box\",\"pose\":{\"t\":[" + std::to_string(x) + "," + std::to_string(y) +
           "," + std::to_string(z) + "],\"q\":[1,0,0,0]},\"size\":{\"x\":" + std::to_string(sx) +
           ",\"y\":" + std::to_string(sy) + ",\"z\":" + std::to_string(sz) + "}}";
  };
  return "{\"name\":\"tiny\",\"objects\":[{\"name\":\"table\",\"role\":\"table\","
         "\"shape\":\"plane\",\"pose\":{\"t\":[0,0,0],\"q\":[1,0,0,0]},\"size\":{\"x\":2,"
         "\"y\":2}}," +
         box("a", "graspable", 0.5, -0.1, 0.025, 0.05, 0.05, 0.05) + "," +
         box("b", "graspable", 0.5, 0.1, 0.025, 0.05, 0.05, 0.05) + extra + "]}";
}

std::string BlockAt(double x, double y) {
  return ",{\"name\":\"block\",\"role\":\"obstacle\",\"shape\":\"box\",\"pose\":{\"t\":[" +
         std::to_string(x) + "," + std::to_string(y) +
         ",0.05],\"q\":[1,0,0,0]},\"size\":{\"x\":0.1,\"y\":0.1,\"z\":0.1}}";
}

// One PickAndPlaceOnTable of `object` from (0.5, -0.1) to (x_f, y_f); TOP = 0.25 m.
std::string OneTaskProgram(const std::string& object, double x_f, double y_f,
                           const std::string& descend_z = "\"z_m\":0.025") {
  const std::string pose_i = "{\"t\":[0.5,-0.1,0.025],\"q\":[1,0,0,0]}";
  const std::string pose_f =
      "{\"t\":[" + std::to_string(x_f) + "," + std::to_string(y_f) + ",0.025],\"q\":[1,0,0,0]}";
  const std::string xf = std::to_string(x_f), yf = std::to_string(y_f);
  return "{\"format\":\"pbdvr-task-program\",\"version\":1,\"workspace\":\"tiny\","
         "\"environment\":{\"TABLE\":0,\"TOP\":0.25,\"DOWN\":{}},\"tasks\":[{\"index\":1,"
         "\"type\":\"PickAndPlaceOnTable\",\"object\":\"" +
         object + "\",\"target\":\"\",\"pick_pose\":" + pose_i + ",\"place_pose\":" + pose_f +
         ",\"basic_tasks\":["
         "{\"op\":\"Move_xy\",\"arg\":\"x_i, y_i\",\"x_m\":0.5,\"y_m\":-0.1},"
         "{\"op\":\"Move_z\",\"arg\":\"z_i\"," +
         descend_z +
         "},"
         "{\"op\":\"Rot_z\",\"arg\":\"θ_i\",\"yaw_rad\":0},"
         "{\"op\":\"AttachObj\",\"arg\":\"\"},"
         "{\"op\":\"Move_z\",\"arg\":\"TOP\",\"z_m\":0.275},"
         "{\"op\":\"Move_xy\",\"arg\":\"x_f, y_f\",\"x_m\":" +
         xf + ",\"y_m\":" + yf +
         "},"
         "{\"op\":\"Move_z\",\"arg\":\"TABLE\",\"z_m\":0.025},"
         "{\"op\":\"DetachObj\",\"arg\":\"\"},"
         "{\"op\":\"Move_z\",\"arg\":\"TOP\",\"z_m\":0.275},"
         "{\"op\":\"Rot_z\",\"arg\":\"θ_f\",\"yaw_rad\":0}]}],\"issues\":[]}";
}

TEST(RobotCli, SimulatesATaskProgramStepByStep) {
  TempDir d;
  WriteText(d.Path("scene.json"), TinyScene());
  WriteText(d.Path("program.json"), OneTaskProgram("a", 0.4, -0.25));
  const auto r = RunPbdvr({"simulate", d.Path("program.json"), "--robot", "puma560", "--scene",
                           d.Path("scene.json"), "-o", d.Path("sim")});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("pass, 1 tasks (10 basic tasks"), std::string::npos) << r.out;
  const std::string steps = ReadText(d.Path("sim/steps.csv"));
  EXPECT_EQ(std::count(steps.begin(), steps.end(), '\n'), 11) << steps;
  EXPECT_EQ(steps.substr(0, steps.find('\n')),
            "task,step,op,arg,t_start,t_end,waypoints,carried_clearance_m,arm_clearance_m,passed,"
            "problem");
  for (const char* f : {"joints.csv", "joints.json", "verdict.json", "config.toml"}) {
    EXPECT_TRUE(Exists(d.Path(std::string("sim/") + f))) << f;
  }
  EXPECT_NE(ReadText(d.Path("sim/verdict.json")).find("\"kind\": \"task-program\""),
            std::string::npos);
}

TEST(RobotCli, ProgramResolvedAgainstTheSessionRunsInTheSessionsObjects) {
  // `pbdvr tasks` without --workspace: the program's workspace is the session's own objects.
  TempDir d;
  ASSERT_EQ(RunPbdvr({"synth", "ch3-exp2", "--seed", "1", "-o", d.Path("c3.db")}).exit_code, 0);
  const auto tasks = RunPbdvr({"tasks", d.Path("c3.db"), "-o", d.Path("program.json")});
  ASSERT_EQ(tasks.exit_code, 0) << tasks.err;
  const auto r = RunPbdvr({"simulate", d.Path("program.json"), "--robot", "puma560+barrett",
                           "--simulate.base_y_m", "0.5", "--simulate.base_z_m", "0.4",
                           "--simulate.base_yaw_deg", "-90", "-o", d.Path("sim")});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("pass, 3 tasks (30 basic tasks"), std::string::npos) << r.out;
}

TEST(RobotCli, FailingProgramNamesTheStep) {
  TempDir d;
  // The place is inside a block.
  WriteText(d.Path("scene.json"), TinyScene(BlockAt(0.4, -0.25)));
  WriteText(d.Path("program.json"), OneTaskProgram("a", 0.4, -0.25));
  auto r = RunPbdvr(
      {"simulate", d.Path("program.json"), "--scene", d.Path("scene.json"), "-o", d.Path("sim")});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("task 1 step 7 Move_z(TABLE): "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("carried 'a' collides with 'block'"), std::string::npos) << r.out;
  EXPECT_NE(ReadText(d.Path("sim/steps.csv")).find(",0,"), std::string::npos);
  // An unreachable place: the waypoint's step is named.
  WriteText(d.Path("scene2.json"), TinyScene());
  WriteText(d.Path("far.json"), OneTaskProgram("a", 1.6, -0.25));
  r = RunPbdvr(
      {"simulate", d.Path("far.json"), "--scene", d.Path("scene2.json"), "-o", d.Path("far")});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("task 1 step 6 Move_xy(x_f, y_f): "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("unreachable"), std::string::npos) << r.out;
}

TEST(RobotCli, BadProgramsFailWithOneLine) {
  TempDir d;
  WriteText(d.Path("scene.json"), TinyScene());
  WriteText(d.Path("missing.json"), OneTaskProgram("c", 0.4, -0.25));
  WriteText(d.Path("malformed.json"), OneTaskProgram("a", 0.4, -0.25, "\"z\":0.025"));
  WriteText(d.Path("noscene.json"), OneTaskProgram("a", 0.4, -0.25));
  auto r = RunPbdvr(
      {"simulate", d.Path("missing.json"), "--scene", d.Path("scene.json"), "-o", d.Path("o")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("task 1 (PickAndPlaceOnTable of 'c')"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown object 'c'"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = RunPbdvr(
      {"simulate", d.Path("malformed.json"), "--scene", d.Path("scene.json"), "-o", d.Path("o")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("tasks[0].basic_tasks[1]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("z_m"), std::string::npos) << r.err;
  // Workspace "tiny" is not in datasets/scenes and no --scene is given.
  r = RunPbdvr({"simulate", d.Path("noscene.json"), "-o", d.Path("o")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("workspace 'tiny' has no scene file"), std::string::npos) << r.err;
  r = RunPbdvr({"simulate", d.Path("noscene.json"), "--robot", "r2d2", "--scene",
                d.Path("scene.json"), "-o", d.Path("o")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown robot 'r2d2'"), std::string::npos) << r.err;
  r = RunPbdvr({"simulate", d.Path("noscene.json"), "--scene", d.Path("scene.json"), "--repair",
                "-o", d.Path("o")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(Exists(d.Path("o")));
}

TEST(RobotCli, SimulatesAPregraspPlanWithItsHandOrientation) {
  TempDir d;
  std::string w, o;
  for (int k = 0; k <= 10; ++k) {
    const std::string t = std::to_string(0.2 * k);
    w += std::string(k ? "," : "") + "{\"t\":" + t +
         ",\"x\":0.5,\"y\":" + std::to_string(-0.1 + 0.02 * k) + ",\"z\":0.3}";
    o += std::string(k ? "," : "") + "{\"t\":" + t + ",\"q\":[1,0,0,0]}";
  }
  WriteText(d.Path("plan.json"),
            "{\"format\":\"pbdvr pregrasp plan\",\"trajectory\":{"
            "\"waypoints\":[" +
                w + "]},\"orientations\":[" + o + "]}");
  auto r = RunPbdvr(
      {"simulate", d.Path("plan.json"), "--robot", "puma560+barrett", "-o", d.Path("sim")});
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_TRUE(Exists(d.Path("sim/joints.csv")));
  r = RunPbdvr({"simulate", d.Path("plan.json"), "--repair", "-o", d.Path("bad")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(Exists(d.Path("bad")));
}

// A cubic through a 10 cm block at (0.5, 0, 0.05) at 8-11 cm height.
std::string CurveThroughBlock(double y0) {
  return "{\"degree\":3,\"knots\":[0,0,0,0,0.5,1,1,1,1],\"control_points\":[[0.5," +
         std::to_string(y0) +
         ",0.08],[0.52,-0.12,0.09],[0.5,0,0.08],[0.48,0.12,0.09],[0.5,0.25,0.08]]}";
}

TEST(RobotCli, RepairReplansTheCollidingSection) {
  TempDir d;
  WriteText(d.Path("scene.json"),
            "{\"name\":\"block\",\"objects\":[{\"name\":\"table\",\"role\":\"table\","
            "\"shape\":\"plane\",\"pose\":{\"t\":[0,0,0],\"q\":[1,0,0,0]},\"size\":{\"x\":2,"
            "\"y\":2}}" +
                BlockAt(0.5, 0.0) + "]}");
  WriteText(d.Path("curve.json"), CurveThroughBlock(-0.3));
  auto r = RunPbdvr(
      {"trajectory", d.Path("curve.json"), "--sample-period", "0.05", "-o", d.Path("traj.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"simulate", d.Path("traj.json"), "--scene", d.Path("scene.json"), "--repair", "-o",
                d.Path("rep")});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("repair: 1 section(s) replanned"), std::string::npos) << r.out;
  const std::string repaired = ReadText(d.Path("rep/repaired_trajectory.json"));
  EXPECT_NE(repaired.find("\"status\": \"repaired\""), std::string::npos);
  EXPECT_NE(repaired.find("\"waypoints\""), std::string::npos);
  EXPECT_TRUE(Exists(d.Path("rep/original_verdict.json")));
  // Same seed, same bytes.
  r = RunPbdvr({"simulate", d.Path("traj.json"), "--scene", d.Path("scene.json"), "--repair", "-o",
                d.Path("rep2")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadText(d.Path("rep2/repaired_trajectory.json")), repaired);
  // Starting inside the block: one line, exit 1, nothing written.
  WriteText(d.Path("inside.json"), CurveThroughBlock(-0.02));
  r = RunPbdvr({"trajectory", d.Path("inside.json"), "-o", d.Path("inside_traj.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"simulate", d.Path("inside_traj.json"), "--scene", d.Path("scene.json"), "--repair",
                "-o", d.Path("bad")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("starts in collision"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(d.Path("bad")));
  // --repair needs a scene.
  r = RunPbdvr({"simulate", d.Path("traj.json"), "--repair", "-o", d.Path("bad")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(Exists(d.Path("bad")));
}

TEST(RobotCli, SimulatesTouchingContactsWithoutAborting) {
  // The lead's reproducer: ch3-exp1 seed 2 has nearly coplanar contacts on which FCL's EPA
  // (libccd) asserted and aborted the process; simulate must give its verdict instead.
  TempDir d;
  ASSERT_EQ(RunPbdvr({"synth", "ch3-exp1", "--seed", "2", "-o", d.Path("c1.db")}).exit_code, 0);
  const auto tasks = RunPbdvr({"tasks", d.Path("c1.db"), "--workspace",
                               std::string(PBDVR_SOURCE_DIR) + "/datasets/scenes/ch3-exp1.json",
                               "-o", d.Path("program.json")});
  ASSERT_EQ(tasks.exit_code, 0) << tasks.err;
  // The Barrett hand passes; the parallel jaw's link 4 really hits a box (exit 1, a verdict).
  for (const auto& [robot, code] :
       {std::pair<std::string, int>{"puma560+barrett", 0}, {"puma560+parallel_jaw", 1}}) {
    const auto r = RunPbdvr(
        {"simulate", d.Path("program.json"), "--robot", robot, "-o", d.Path("sim-" + robot)});
    EXPECT_EQ(r.exit_code, code) << robot << r.err << r.out;
    EXPECT_NE(r.out.find(code == 0 ? ": pass, 8 tasks" : ": FAIL, "), std::string::npos) << r.out;
  }
}

}  // namespace
}  // namespace pbdvr::testing
