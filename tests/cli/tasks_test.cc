// End-to-end: pbdvr synth ch3-exp2 | grasping | tasks, calibrate registration, and bad input.

#include <algorithm>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

using nlohmann::json;

const std::string kScenes = std::string(PBDVR_SOURCE_DIR) + "/datasets/scenes/";

class TasksCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const auto r = RunPbdvr({"synth", "ch3-exp2", "--seed", "1", "-o", dir_->Path("demo.db")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static TempDir* dir_;
};
TempDir* TasksCli::dir_ = nullptr;

TEST_F(TasksCli, TasksFromDeviceDataAlone) {
  TempDir out;
  const auto r = RunPbdvr({"tasks", dir_->Path("demo.db"), "-o", out.Path("program.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3 tasks"), std::string::npos) << r.out;
  const json p = json::parse(ReadText(out.Path("program.json")));
  EXPECT_EQ(p["status"], "complete");
  ASSERT_EQ(p["tasks"].size(), 3u);
  EXPECT_EQ(p["tasks"][0]["type"], "PegInHole");
  EXPECT_EQ(p["tasks"][1]["type"], "PickAndPlaceOnTable");
  EXPECT_EQ(p["tasks"][2]["type"], "PickAndPlaceOnObj");
  EXPECT_EQ(p["tasks"][2]["target"], "yellow_box");
  EXPECT_EQ(p["tasks"][2]["basic_tasks"].size(), 10u);
  const std::string listing = ReadText(out.Path("program.txt"));
  EXPECT_NE(listing.find("Move_z(DOWN)"), std::string::npos);
}

TEST_F(TasksCli, GraspingThenTasksUsesTheStoredEvents) {
  TempDir out;
  auto r = RunPbdvr({"grasping", dir_->Path("demo.db"), "-o", out.Path("g.db")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3 grasps, 3 releases"), std::string::npos) << r.out;
  r = RunPbdvr(
      {"tasks", out.Path("g.db"), "-o", out.Path("p.json"), "--listing", out.Path("listing.txt")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("recomputed"), std::string::npos) << r.out;
  EXPECT_TRUE(Exists(out.Path("listing.txt")));
  EXPECT_EQ(json::parse(ReadText(out.Path("p.json")))["tasks"].size(), 3u);
  // A second run does not replace the output unless asked to.
  r = RunPbdvr({"grasping", dir_->Path("demo.db"), "-o", out.Path("g.db")});
  ExpectOneLineError(r, 1, "--overwrite");
  // Kept unless --recompute.
  r = RunPbdvr({"grasping", out.Path("g.db"), "-o", out.Path("g2.db")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("kept"), std::string::npos);
  // The stored events name an object the given scene lacks.
  r = RunPbdvr({"tasks", out.Path("g.db"), "--scene", kScenes + "ch3-exp1.json", "-o",
                out.Path("bad.json")});
  ExpectOneLineError(r, 1, "unknown object 'cylinder'");
  EXPECT_FALSE(Exists(out.Path("bad.json")));
  EXPECT_FALSE(Exists(out.Path("bad.txt")));
}

TEST_F(TasksCli, SceneWithoutTableAndCorruptFiles) {
  TempDir out;
  WriteText(out.Path("notable.json"),
            R"({"objects": [{"name": "b", "role": "graspable", "shape": "box",)"
            R"( "size": {"x": 0.05, "y": 0.05, "z": 0.05}}]})");
  auto r = RunPbdvr({"tasks", dir_->Path("demo.db"), "--scene", out.Path("notable.json"), "-o",
                     out.Path("p.json")});
  ExpectOneLineError(r, 1, "no table");
  WriteText(out.Path("broken.json"), R"({"objects": [)");
  r = RunPbdvr({"grasping", dir_->Path("demo.db"), "--scene", out.Path("broken.json"), "-o",
                out.Path("g.db")});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  WriteText(out.Path("garbage.db"), "this is not a session");
  r = RunPbdvr({"tasks", out.Path("garbage.db"), "-o", out.Path("p.json")});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  r = RunPbdvr(
      {"tasks", dir_->Path("demo.db"), "-o", out.Path("p.json"), "--grasp.min_fingers", "9"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = RunPbdvr({"tasks", dir_->Path("demo.db"), "--no-such-flag", "-o", out.Path("p.json")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(ListDir(out.dir()),
            (std::vector<std::string>{"broken.json", "garbage.db", "notable.json"}));
}

TEST(TasksCliInput, SessionWithoutTrackerData) {
  TempDir out;
  std::string glove = "device_id,t";
  for (int i = 0; i < 22; ++i) glove += ",a" + std::to_string(i);
  glove += "\n1,0";
  for (int i = 0; i < 22; ++i) glove += ",0.1";
  glove += "\n";
  WriteText(out.Path("glove.csv"), glove);
  auto r = RunPbdvr({"import", out.Path("glove.csv"), "-o", out.Path("g.db")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  WriteText(out.Path("pairs.csv"),
            "tracker_x,tracker_y,tracker_z,world_x,world_y,world_z\n0,0,0,1,0,0\n1,0,0,2,0,0\n"
            "0,1,0,1,1,0\n0,0,1,1,0,1\n");
  r = RunPbdvr({"calibrate", "registration", out.Path("pairs.csv"), "-o", out.Path("reg.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"tasks", out.Path("g.db"), "--scene", kScenes + "ch3-exp1.json", "--registration",
                out.Path("reg.json"), "-o", out.Path("p.json")});
  ExpectOneLineError(r, 1, "no tracker data");
  r = RunPbdvr(
      {"tasks", out.Path("g.db"), "--scene", kScenes + "ch3-exp1.json", "-o", out.Path("p.json")});
  ExpectOneLineError(r, 1, "world_from_transmitter");
  EXPECT_FALSE(Exists(out.Path("p.json")));
}

TEST(CalibrateRegistrationCli, ResidualsAndBadInput) {
  TempDir out;
  // World = transmitter rotated 90 deg about z and shifted by (1, 2, 3).
  WriteText(out.Path("pairs.csv"),
            "tracker_x,tracker_y,tracker_z,world_x,world_y,world_z\n"
            "0,0,0,1,2,3\n1,0,0,1,3,3\n0,1,0,0,2,3\n0,0,1,1,2,4\n1,1,1,0,3,4\n");
  auto r = RunPbdvr({"calibrate", "registration", out.Path("pairs.csv"), "-o", out.Path("r.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(ReadText(out.Path("r.json")));
  EXPECT_LT(j["rms_residual_m"].get<double>(), 1e-9);
  EXPECT_NEAR(j["world_from_transmitter"]["t"][1].get<double>(), 2.0, 1e-9);
  EXPECT_EQ(j["residuals_m"].size(), 5u);
  // Far-off point: written, but reported as a poor fit (exit 1).
  WriteText(out.Path("poor.csv"),
            "tracker_x,tracker_y,tracker_z,world_x,world_y,world_z\n"
            "0,0,0,1,2,3\n1,0,0,1,3,3\n0,1,0,0,2,3\n0,0,1,1.5,2,4\n");
  r = RunPbdvr({"calibrate", "registration", out.Path("poor.csv"), "-o", out.Path("poor.json")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Exists(out.Path("poor.json")));
  WriteText(out.Path("cols.csv"), "tracker_x,tracker_y,world_x,world_y,world_z\n0,0,1,2,3\n");
  r = RunPbdvr({"calibrate", "registration", out.Path("cols.csv"), "-o", out.Path("c.json")});
  ExpectOneLineError(r, 1, "tracker_z");
  WriteText(out.Path("two.csv"),
            "tracker_x,tracker_y,tracker_z,world_x,world_y,world_z\n0,0,0,1,2,3\n1,0,0,1,3,3\n");
  r = RunPbdvr({"calibrate", "registration", out.Path("two.csv"), "-o", out.Path("t.json")});
  ExpectOneLineError(r, 1, "at least 3");
  WriteText(out.Path("nan.csv"),
            "tracker_x,tracker_y,tracker_z,world_x,world_y,world_z\n0,0,0,1,2,3\n1,0,0,nan,3,3\n"
            "0,1,0,0,2,3\n");
  r = RunPbdvr({"calibrate", "registration", out.Path("nan.csv"), "-o", out.Path("n.json")});
  ExpectOneLineError(r, 1, "world_x");
  EXPECT_FALSE(Exists(out.Path("c.json")) || Exists(out.Path("t.json")) ||
               Exists(out.Path("n.json")));
}

}  // namespace
}  // namespace pbdvr::testing
