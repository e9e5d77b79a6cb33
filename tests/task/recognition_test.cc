#include "pbdvr/task/recognition.h"

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "task_scenes.h"

namespace pbdvr::task {
namespace {

using testing::At;
using testing::DemoBuilder;

TEST(Recognition, PickAndPlaceOnTable) {
  DemoBuilder b;
  b.Grasp(1.0, "red").Release(2.0, "red", At(0.2, 0.1, 0.726, 0.3));
  const auto r = RecogniseTasks({}, b.demo);
  ASSERT_EQ(r.tasks.size(), 1u);
  EXPECT_TRUE(r.issues.empty());
  EXPECT_EQ(r.status, RecognitionResult::Status::kComplete);
  const HighLevelTask& t = r.tasks[0];
  EXPECT_EQ(t.type, TaskType::kPickAndPlaceOnTable);
  EXPECT_EQ(t.object, "red");
  EXPECT_TRUE(t.target.empty());
  EXPECT_DOUBLE_EQ(t.z_f_m, 0.7);
  EXPECT_EQ(t.grasp_t_ns, 1'000'000'000);
  EXPECT_EQ(t.release_t_ns, 2'000'000'000);
  EXPECT_TRUE(t.pick_pose.isApprox(At(0.1, 0, 0.725)));
}

TEST(Recognition, PickAndPlaceOnObjWithZfFromTheContact) {
  DemoBuilder b;
  b.Grasp(1.0, "red").Release(2.0, "red", At(-0.195, 0.104, 0.777, 0.1));
  const auto r = RecogniseTasks({}, b.demo);
  ASSERT_EQ(r.tasks.size(), 1u);
  EXPECT_EQ(r.tasks[0].type, TaskType::kPickAndPlaceOnObj);
  EXPECT_EQ(r.tasks[0].target, "blue");
  EXPECT_DOUBLE_EQ(r.tasks[0].z_f_m, 0.75);  // top face of blue
  EXPECT_NEAR(r.tasks[0].target_from_object.translation().x(), 0.005, 1e-12);
}

TEST(Recognition, StackOfThree) {
  DemoBuilder b;
  b.Grasp(1.0, "red").Release(2.0, "red", At(-0.2, 0.1, 0.775));
  b.Grasp(3.0, "peg").Release(4.0, "peg", At(-0.2, 0.1, 0.8 + 0.03));
  const auto r = RecogniseTasks({}, b.demo);
  ASSERT_EQ(r.tasks.size(), 2u);
  EXPECT_EQ(r.tasks[1].type, TaskType::kPickAndPlaceOnObj);
  EXPECT_EQ(r.tasks[1].target, "red");  // red now lies on blue: the peg is on red's top
  EXPECT_DOUBLE_EQ(r.tasks[1].z_f_m, 0.8);
}

TEST(Recognition, PegInHole) {
  DemoBuilder b;
  // Container top at 0.76; peg bottom 2 cm below it.
  b.Grasp(1.0, "peg").Release(2.0, "peg", At(0.302, 0.199, 0.74 + 0.03));
  const auto r = RecogniseTasks({}, b.demo);
  ASSERT_EQ(r.tasks.size(), 1u);
  EXPECT_EQ(r.tasks[0].type, TaskType::kPegInHole);
  EXPECT_EQ(r.tasks[0].target, "box");
  // Beside the hole, on the container's top: a stack on the container, not a peg-in-hole.
  DemoBuilder c;
  c.Grasp(1.0, "peg").Release(2.0, "peg", At(0.335, 0.2, 0.76 + 0.03));
  const auto s = RecogniseTasks({}, c.demo);
  ASSERT_EQ(s.tasks.size(), 1u);
  EXPECT_EQ(s.tasks[0].type, TaskType::kPickAndPlaceOnObj);
}

TEST(Recognition, ReleasedInMidAirIsReported) {
  DemoBuilder b;
  b.Grasp(1.0, "red").Release(2.0, "red", At(0.2, 0.1, 0.80));
  const auto r = RecogniseTasks({}, b.demo);
  EXPECT_TRUE(r.tasks.empty());
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_EQ(r.issues[0].kind, IssueKind::kReleasedInMidAir);
  EXPECT_EQ(r.status, RecognitionResult::Status::kIssues);
  EXPECT_NE(r.issues[0].message.find("0.075 m above the table"), std::string::npos);
}

TEST(Recognition, DroppedWhileMoving) {
  DemoBuilder b;
  b.Grasp(1.0, "red").Release(2.0, "red", At(0.2, 0.1, 0.85), 0.8);
  const auto r = RecogniseTasks({}, b.demo);
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_EQ(r.issues[0].kind, IssueKind::kDropped);
  EXPECT_TRUE(r.tasks.empty());
}

TEST(Recognition, RegraspBeforePlacingMergesWithTheNextRelease) {
  DemoBuilder b;
  b.Grasp(1.0, "red").Release(2.0, "red", At(0.15, 0.05, 0.82)).Grasp(2.5, "red");
  b.Release(3.5, "red", At(0.2, 0.1, 0.725));
  const auto r = RecogniseTasks({}, b.demo);
  ASSERT_EQ(r.tasks.size(), 1u);
  EXPECT_EQ(r.tasks[0].grasp_t_ns, 1'000'000'000);  // the operation starts at the first grasp
  EXPECT_TRUE(r.tasks[0].pick_pose.isApprox(At(0.1, 0, 0.725)));
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_EQ(r.issues[0].kind, IssueKind::kRegrasped);
  EXPECT_FALSE(IsFailure(r.issues[0].kind));
  // Regrasped after the window: a mid-air release, then a new operation from mid-air.
  DemoBuilder c;
  c.Grasp(1.0, "red").Release(2.0, "red", At(0.15, 0.05, 0.82)).Grasp(9.0, "red");
  c.Release(10.0, "red", At(0.2, 0.1, 0.725));
  const auto s = RecogniseTasks({}, c.demo);
  ASSERT_EQ(s.issues.size(), 1u);
  EXPECT_EQ(s.issues[0].kind, IssueKind::kReleasedInMidAir);
  ASSERT_EQ(s.tasks.size(), 1u);
  EXPECT_NEAR(s.tasks[0].pick_pose.translation().z(), 0.82, 1e-12);
}

TEST(Recognition, TiltedAndStillHeld) {
  DemoBuilder b;
  Eigen::Isometry3d tilted = At(0.2, 0.1, 0.73);
  tilted.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix();
  b.Grasp(1.0, "red").Release(2.0, "red", tilted).Grasp(3.0, "blue");
  const auto r = RecogniseTasks({}, b.demo);
  ASSERT_EQ(r.issues.size(), 2u);
  EXPECT_EQ(r.issues[0].kind, IssueKind::kNotUpright);
  EXPECT_EQ(r.issues[1].kind, IssueKind::kStillHeld);
  EXPECT_EQ(r.issues[1].object, "blue");
}

TEST(Recognition, BadEventsAreErrors) {
  DemoBuilder unknown;
  unknown.Grasp(1.0, "green");
  try {
    RecogniseTasks({}, unknown.demo);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown object 'green'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("event 1"), std::string::npos);
  }
  DemoBuilder twice;
  twice.Grasp(1.0, "red").Grasp(2.0, "blue");
  EXPECT_THROW(RecogniseTasks({}, twice.demo), Error);
  DemoBuilder orphan;
  orphan.Release(1.0, "red", At(0, 0, 0.725));
  EXPECT_THROW(RecogniseTasks({}, orphan.demo), Error);
  DemoBuilder table;
  table.Grasp(1.0, "table");
  EXPECT_THROW(RecogniseTasks({}, table.demo), Error);
  DemoBuilder unsorted;
  unsorted.Grasp(2.0, "red").Release(1.0, "red", At(0, 0, 0.725));
  EXPECT_THROW(RecogniseTasks({}, unsorted.demo), Error);
  DemoBuilder no_table;
  no_table.demo.scene.objects.erase(no_table.demo.scene.objects.begin());
  EXPECT_THROW(RecogniseTasks({}, no_table.demo), Error);
}

}  // namespace
}  // namespace pbdvr::task
