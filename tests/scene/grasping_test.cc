#include "pbdvr/scene/grasping.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/hand/postures.h"
#include "testing/scenes.h"

namespace pbdvr::scene {
namespace {

using Eigen::Vector3d;
using testing::At;

HandContact C(const std::string& part, int finger, Vector3d p, Vector3d n, double d = 0.0) {
  HandContact c;
  c.object = "red";
  c.hand_part = part;
  c.finger = finger;
  c.phalanx = 2;
  c.point_world = p;
  c.normal_world = n.normalized();
  c.distance_m = d;
  return c;
}

TEST(GraspCondition, ThumbOpposingAFingerOnParallelFaces) {
  const GraspOptions o;
  const std::vector<HandContact> pinch = {C("thumb_distal", 0, {0, -0.025, 0}, {0, -1, 0}),
                                          C("index_distal", 1, {0, 0.025, 0}, {0, 1, 0})};
  const GraspCheck g = EvaluateGrasp(pinch, "red", o, 0.004);
  EXPECT_TRUE(g.grasped) << g.reason;
  EXPECT_EQ(g.parts, (std::vector<std::string>{"thumb_distal", "index_distal"}));
  EXPECT_FALSE(EvaluateGrasp(pinch, "blue", o, 0.004).grasped);  // contacts of another object
}

TEST(GraspCondition, NeedsTheThumb) {
  const std::vector<HandContact> no_thumb = {C("index_distal", 1, {0, -0.025, 0}, {0, -1, 0}),
                                             C("middle_distal", 2, {0, 0.025, 0}, {0, 1, 0})};
  const GraspCheck g = EvaluateGrasp(no_thumb, "red", {}, 0.004);
  EXPECT_FALSE(g.grasped);
  EXPECT_EQ(g.reason, "the thumb does not touch");
  EXPECT_FALSE(
      EvaluateGrasp({C("thumb_distal", 0, {0, 0, 0}, {0, -1, 0})}, "red", {}, 0.004).grasped);
}

TEST(GraspCondition, FrictionConeDecides) {
  // Contacts on adjacent faces (normals 90 degrees apart): the grasp line meets each normal at
  // 45 degrees, outside the cone of mu = 0.5 (26.6 deg) and inside that of mu = 1.2 (50.2 deg).
  const std::vector<HandContact> corner = {C("thumb_distal", 0, {0.025, 0, 0}, {1, 0, 0}),
                                           C("index_distal", 1, {0, 0.025, 0}, {0, 1, 0})};
  GraspOptions o;
  EXPECT_FALSE(EvaluateGrasp(corner, "red", o, 0.004).grasped);
  o.friction_coefficient = 1.2;
  EXPECT_TRUE(EvaluateGrasp(corner, "red", o, 0.004).grasped);
  // Both fingers on the same face push the same way: never a grasp.
  o.friction_coefficient = 5.0;
  const std::vector<HandContact> same = {C("thumb_distal", 0, {0, 0.025, 0}, {0, 1, 0}),
                                         C("index_distal", 1, {0.02, 0.025, 0}, {0, 1, 0})};
  EXPECT_FALSE(EvaluateGrasp(same, "red", o, 0.004).grasped);
  // Too far for the epsilon.
  auto far = std::vector<HandContact>{C("thumb_distal", 0, {0, -0.025, 0}, {0, -1, 0}, 0.006),
                                      C("index_distal", 1, {0, 0.025, 0}, {0, 1, 0})};
  EXPECT_FALSE(EvaluateGrasp(far, "red", GraspOptions{}, 0.004).grasped);
  EXPECT_TRUE(EvaluateGrasp(far, "red", GraspOptions{}, 0.008).grasped);
  // Three fingers required, two present.
  o = GraspOptions{};
  o.min_fingers = 3;
  EXPECT_FALSE(EvaluateGrasp(far, "red", o, 0.008).grasped);
}

TEST(GraspCondition, PinchPostureFromTheHandModel) {
  const Scene scene = testing::TwoBoxes();
  const hand::HandModel model;
  const Vector3d centre = scene.Require("red", "t").world_from_object.translation();
  const auto pinch = hand::PlacePinch(model, centre, Vector3d::UnitY(), 0.05, 0.001);
  const auto pose = model.Pose(pinch.joints, pinch.world_from_receiver);
  // The tips are on either side of the box along y, 1 mm deep in total.
  EXPECT_NEAR(pose.world_from_fingertip[0].translation().y() - centre.y(), -0.025 - 0.010 + 0.0005,
              1e-3);
  ContactFinder finder(scene);
  const auto contacts = finder.Find(pose, {}, ContactOptions{});
  bool thumb = false, index = false;
  for (const auto& c : contacts) {
    if (c.hand_part == "thumb_distal") {
      thumb = true;
      EXPECT_TRUE(c.normal_world.isApprox(-Vector3d::UnitY(), 1e-9));
      EXPECT_LT(c.distance_m, 0.0);
    }
    if (c.hand_part == "index_distal") {
      index = true;
      EXPECT_TRUE(c.normal_world.isApprox(Vector3d::UnitY(), 1e-9));
    }
    EXPECT_EQ(c.object, "red");
  }
  EXPECT_TRUE(thumb && index);
  EXPECT_TRUE(EvaluateGrasp(contacts, "red", {}, 0.004).grasped);
  // The open hand at the same place touches nothing.
  const auto open = model.Pose(hand::PinchPosture(0.0),
                               hand::ReceiverForClosure(model, 0.0, centre, Vector3d::UnitY()));
  EXPECT_FALSE(EvaluateGrasp(finder.Find(open, {}, ContactOptions{}), "red", {}, 0.004).grasped);
}

TEST(GraspCondition, TipDistanceFallsWithClosure) {
  const hand::HandModel model;
  double last = 1.0;
  for (int i = 0; i <= 20; ++i) {
    const double d = hand::PinchTipDistance(model, i / 20.0);
    EXPECT_LT(d, last);
    last = d;
  }
  EXPECT_GT(hand::PinchTipDistance(model, 0.0), 0.12);
  EXPECT_LT(hand::PinchTipDistance(model, 1.0), 0.03);
}

// Open at the box, close, lift and carry, open: one grasp and one release; while carried the
// object keeps receiver_from_object (eq. 2.3).
TEST(VirtualGrasping, GraspCarryRelease) {
  const Scene scene = testing::TwoBoxes();
  const hand::HandModel model;
  const Vector3d start = scene.Require("red", "t").world_from_object.translation();
  const auto pinch = hand::PlacePinch(model, start, Vector3d::UnitY(), 0.05, 0.001);
  std::vector<HandFrame> frames;
  int64_t t = 0;
  // The receiver stays still while the fingers close and open (as a real hand does).
  auto add = [&](double closure, const Vector3d& offset) {
    HandFrame f;
    f.t_ns = t;
    t += 10'000'000;
    f.joints = hand::PinchPosture(closure);
    f.world_from_receiver = Eigen::Translation3d(offset) * pinch.world_from_receiver;
    frames.push_back(f);
  };
  for (int i = 0; i <= 10; ++i) add(pinch.closure * i / 10.0, Vector3d::Zero());
  const Vector3d move(0.2, 0.05, 0.0);
  for (int i = 1; i <= 20; ++i) {
    const double s = i / 20.0;
    add(pinch.closure, s * move + Vector3d(0, 0, 0.1 * std::sin(M_PI * s)));
  }
  for (int i = 1; i <= 10; ++i) add(pinch.closure * (1.0 - i / 10.0), move);
  const Vector3d goal = start + move;
  const GraspingResult r = RunVirtualGrasping({}, scene, model, frames);
  ASSERT_EQ(r.events.size(), 2u) << r.summary;
  EXPECT_EQ(r.events[0].kind, "grasp");
  EXPECT_EQ(r.events[1].kind, "release");
  EXPECT_EQ(r.events[1].object, "red");
  EXPECT_GT(r.events[1].t_ns, r.events[0].t_ns);
  const Eigen::Isometry3d final_pose = r.final_poses.at("red");
  EXPECT_NEAR((final_pose.translation() - goal).norm(), 0.0, 1e-6);
  EXPECT_NEAR(Tilt(final_pose), 0.0, 1e-6);
  // Eq. 2.3: receiver_from_object is the same in every recorded pose while held.
  const Eigen::Isometry3d rfo0 =
      frames[10].world_from_receiver.inverse() * scene.Require("red", "t").world_from_object;
  for (const auto& p : r.poses) {
    if (p.object != "red" || p.t_ns <= r.events[0].t_ns || p.t_ns >= r.events[1].t_ns) continue;
    const auto& f = frames[p.t_ns / 10'000'000];
    EXPECT_TRUE((f.world_from_receiver.inverse() * p.world_from_object).isApprox(rfo0, 1e-9));
  }
  EXPECT_EQ(r.final_poses.at("blue").translation(),
            scene.Require("blue", "t").world_from_object.translation());
  EXPECT_FALSE(r.contacts.empty());
}

// Frames of a pinch at the red box every 10 ms: `closures` gives the hand closure per frame
// (1 = the pinch), the receiver carried along `move` while the hand is closed after frame 10.
std::vector<HandFrame> PinchFrames(const std::vector<double>& closures, const Vector3d& move) {
  const Scene scene = testing::TwoBoxes();
  const hand::HandModel model;
  const Vector3d start = scene.Require("red", "t").world_from_object.translation();
  const auto pinch = hand::PlacePinch(model, start, Vector3d::UnitY(), 0.05, 0.001);
  std::vector<HandFrame> frames;
  for (size_t i = 0; i < closures.size(); ++i) {
    HandFrame f;
    f.t_ns = static_cast<int64_t>(i) * 10'000'000;
    f.joints = hand::PinchPosture(pinch.closure * closures[i]);
    const double s = std::clamp((static_cast<double>(i) - 10.0) / 20.0, 0.0, 1.0);
    f.world_from_receiver = Eigen::Translation3d(s * move) * pinch.world_from_receiver;
    frames.push_back(f);
  }
  return frames;
}

std::vector<double> Closures(int frames, const std::vector<std::pair<int, int>>& closed) {
  std::vector<double> c(static_cast<size_t>(frames), 0.0);
  for (const auto& [from, to] : closed) {
    for (int i = from; i < to; ++i) c[static_cast<size_t>(i)] = 1.0;
  }
  return c;
}

GraspOptions Undebounced() {
  GraspOptions o;
  o.grasp_confirm_s = 0;
  o.release_confirm_s = 0;
  return o;
}

// Glove noise makes the condition flicker: one open frame in the middle of a carry is not a
// release (the undebounced rule releases the box in mid-air there).
TEST(VirtualGrasping, AFlickerDoesNotRelease) {
  auto c = Closures(50, {{0, 40}});
  c[20] = 0.0;
  const auto frames = PinchFrames(c, Vector3d(0.2, 0, 0.05));
  const GraspingResult r = RunVirtualGrasping({}, testing::TwoBoxes(), hand::HandModel{}, frames);
  ASSERT_EQ(r.events.size(), 2u) << r.summary;
  EXPECT_EQ(r.events[1].kind, "release");
  EXPECT_GE(r.events[1].t_ns, 40 * 10'000'000);
  const GraspingResult raw =
      RunVirtualGrasping(Undebounced(), testing::TwoBoxes(), hand::HandModel{}, frames);
  ASSERT_GE(raw.events.size(), 2u) << raw.summary;
  EXPECT_EQ(raw.events[1].t_ns, 20 * 10'000'000);  // let go in mid-air
}

// A grasp shorter than grasp_confirm_s (50 ms here, as in ch3-exp2 seed 8) never starts; one
// that lasts is dated at its first frame, as without the debounce, and so is its release.
TEST(VirtualGrasping, ShortGraspsAreIgnoredAndLongOnesDatedAtTheirStart) {
  const auto brief = PinchFrames(Closures(40, {{5, 10}}), Vector3d::Zero());
  EXPECT_EQ(RunVirtualGrasping({}, testing::TwoBoxes(), hand::HandModel{}, brief).grasps, 0);
  EXPECT_EQ(RunVirtualGrasping(Undebounced(), testing::TwoBoxes(), hand::HandModel{}, brief).grasps,
            1);
  const auto carry = PinchFrames(Closures(60, {{5, 40}}), Vector3d(0.2, 0.05, 0));
  const GraspingResult r = RunVirtualGrasping({}, testing::TwoBoxes(), hand::HandModel{}, carry);
  const GraspingResult raw =
      RunVirtualGrasping(Undebounced(), testing::TwoBoxes(), hand::HandModel{}, carry);
  ASSERT_EQ(r.events.size(), 2u) << r.summary;
  ASSERT_EQ(raw.events.size(), 2u) << raw.summary;
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(r.events[i].kind, raw.events[i].kind);
    EXPECT_EQ(r.events[i].t_ns, raw.events[i].t_ns);
  }
  EXPECT_TRUE(r.final_poses.at("red").isApprox(raw.final_poses.at("red"), 1e-12));
  // While the grasp was being confirmed the box already moved with the hand: the recorded
  // poses are those of the undebounced run.
  ASSERT_EQ(r.poses.size(), raw.poses.size());
  for (size_t i = 0; i < r.poses.size(); ++i) {
    EXPECT_EQ(r.poses[i].t_ns, raw.poses[i].t_ns);
    EXPECT_TRUE(r.poses[i].world_from_object.isApprox(raw.poses[i].world_from_object, 1e-12));
  }
}

TEST(VirtualGrasping, UnsortedTimeIsAnError) {
  std::vector<HandFrame> frames(2);
  frames[0].t_ns = 10;
  frames[1].t_ns = 5;
  EXPECT_THROW(RunVirtualGrasping({}, testing::TwoBoxes(), hand::HandModel{}, frames), Error);
}

TEST(SnapFixture, AlignsABoxReleasedNearlyOnTop) {
  const Scene scene = testing::TwoBoxes();
  GraspOptions o;
  o.snap_fixture = true;
  // "red" released 1 cm above "blue" (top at 0.75), 1 cm off-centre, turned 0.2 rad.
  const Eigen::Isometry3d released = At(-0.19, 0.1, 0.775 + 0.01, 0.2);
  std::string on;
  const Eigen::Isometry3d snapped = SnapOnTop(o, scene, {}, "red", released, &on);
  EXPECT_EQ(on, "blue");
  EXPECT_NEAR((snapped.translation() - Vector3d(-0.2, 0.1, 0.775)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(Yaw(snapped), 0.0, 1e-12);
  // Too far off: unchanged.
  on.clear();
  const Eigen::Isometry3d off = At(-0.1, 0.1, 0.785);
  EXPECT_TRUE(SnapOnTop(o, scene, {}, "red", off, &on).isApprox(off));
  EXPECT_TRUE(on.empty());
}

}  // namespace
}  // namespace pbdvr::scene
