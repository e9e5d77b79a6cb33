#include "pbdvr/task/program.h"

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "task_scenes.h"

namespace pbdvr::task {
namespace {

using testing::At;
using testing::DemoBuilder;

std::vector<std::string> Texts(const std::vector<BasicTask>& b) {
  std::vector<std::string> out;
  for (const auto& t : b) out.push_back(t.Text());
  return out;
}

TEST(Program, Table31Decomposition) {
  // Table 3.1 of the thesis, column by column.
  EXPECT_EQ(Texts(SymbolicDecomposition(TaskType::kPickAndPlaceOnTable)),
            (std::vector<std::string>{"Move_xy(x_i, y_i)", "Move_z(z_i)", "Rot_z(θ_i)", "AttachObj",
                                      "Move_z(TOP)", "Move_xy(x_f, y_f)", "Move_z(TABLE)",
                                      "DetachObj", "Move_z(TOP)", "Rot_z(θ_f)"}));
  EXPECT_EQ(Texts(SymbolicDecomposition(TaskType::kPickAndPlaceOnObj))[6], "Move_z(z_f)");
  EXPECT_EQ(Texts(SymbolicDecomposition(TaskType::kPegInHole))[6], "Move_z(DOWN)");
  for (auto type :
       {TaskType::kPickAndPlaceOnTable, TaskType::kPickAndPlaceOnObj, TaskType::kPegInHole}) {
    EXPECT_EQ(SymbolicDecomposition(type).size(), 10u);
  }
}

TEST(Program, ResolvedHeightsInTheDemonstrationLayout) {
  DemoBuilder b;
  b.Grasp(1, "red").Release(2, "red", At(-0.2, 0.1, 0.775, 0.1));   // on blue
  b.Grasp(3, "peg").Release(4, "peg", At(0.3, 0.2, 0.77));          // into the box
  b.Grasp(5, "blue").Release(6, "blue", At(0.0, 0.3, 0.725, 0.4));  // blue (with red) moved
  const auto r = RecogniseTasks({}, b.demo);
  ASSERT_EQ(r.tasks.size(), 3u);
  const Program p = GenerateProgram({}, r.tasks, r.issues, b.demo.scene);
  ASSERT_EQ(p.steps.size(), 3u);
  EXPECT_TRUE(p.complete());
  EXPECT_DOUBLE_EQ(p.environment.table_z_m, 0.7);
  EXPECT_DOUBLE_EQ(p.environment.top_z_m, 0.95);
  const auto& s0 = p.steps[0].basic;
  EXPECT_DOUBLE_EQ(s0[0].x_m, 0.1);
  EXPECT_DOUBLE_EQ(s0[1].z_m, 0.725);
  EXPECT_DOUBLE_EQ(s0[4].z_m, 0.975);    // TOP plus half the box
  EXPECT_NEAR(s0[6].z_m, 0.775, 1e-12);  // z_f = 0.75 plus half the box
  EXPECT_NEAR(s0[9].yaw_rad, 0.1, 1e-12);
  const auto& s1 = p.steps[1].basic;
  EXPECT_NEAR(s1[6].z_m, 0.76 - 0.03 + 0.03, 1e-12);  // DOWN = top - insertion, plus half peg
  EXPECT_NEAR(p.environment.down_z_m.at("box"), 0.73, 1e-12);
  EXPECT_NEAR(s1[5].x_m, 0.3, 1e-12);
  const auto& s2 = p.steps[2].basic;
  EXPECT_NEAR(s2[6].z_m, 0.725, 1e-12);  // TABLE
  const Json j = ProgramToJson(p);
  EXPECT_EQ(j["status"], "complete");
  EXPECT_EQ(j["tasks"].size(), 3u);
  EXPECT_EQ(j["tasks"][1]["type"], "PegInHole");
  EXPECT_EQ(j["tasks"][1]["basic_tasks"][6]["arg"], "DOWN");
  EXPECT_NE(ProgramListing(p).find("2. PegInHole(peg, box)"), std::string::npos);
}

TEST(Program, OtherLayoutByLabel) {
  DemoBuilder b;
  b.Grasp(1, "red").Release(2, "red", At(-0.195, 0.1, 0.775));
  const auto r = RecogniseTasks({}, b.demo);
  scene::Scene ws = b.demo.scene;
  ws.name = "moved";
  for (auto& o : ws.objects) {
    if (o.name == "blue") o.world_from_object = At(0.4, -0.3, 0.725, M_PI / 2);
    if (o.name == "red") o.world_from_object = At(-0.4, 0.0, 0.725);
  }
  const Program p = GenerateProgram({}, r.tasks, r.issues, ws);
  const auto& s = p.steps[0].basic;
  EXPECT_DOUBLE_EQ(s[0].x_m, -0.4);  // picked where red is in this workspace
  // Placed on blue where blue is now: the 5 mm offset turns with blue's yaw.
  EXPECT_NEAR(s[5].x_m, 0.4, 1e-12);
  EXPECT_NEAR(s[5].y_m, -0.3 + 0.005, 1e-12);
  EXPECT_NEAR(s[9].yaw_rad, M_PI / 2, 1e-12);
  EXPECT_EQ(p.workspace, "moved");
  ws.objects.erase(ws.objects.begin() + 2);  // no "blue"
  EXPECT_THROW(GenerateProgram({}, r.tasks, r.issues, ws), Error);
}

TEST(Program, FailedOperationsMakeItIncomplete) {
  DemoBuilder b;
  b.Grasp(1, "red").Release(2, "red", At(0.2, 0.1, 0.9));
  const auto r = RecogniseTasks({}, b.demo);
  const Program p = GenerateProgram({}, r.tasks, r.issues, b.demo.scene);
  EXPECT_FALSE(p.complete());
  EXPECT_EQ(ProgramToJson(p)["status"], "incomplete");
  EXPECT_EQ(ProgramToJson(p)["issues"][0]["kind"], "released_in_mid_air");
  EXPECT_NE(ProgramListing(p).find("INCOMPLETE"), std::string::npos);
}

}  // namespace
}  // namespace pbdvr::task
