#include "pbdvr/hand/hand_model.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"

namespace pbdvr::hand {
namespace {

using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

void ExpectNear(const Vector3d& a, const Vector3d& b, double tol = 1e-12) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << a.transpose() << " vs " << b.transpose();
}

TEST(HandModel, OpenHandFingertipsAlongPalmAxis) {
  HandModel model;
  const HandPose pose = model.PoseInPalm(HandJoints{});
  // Index: MCP at (0.090, 0.030, 0), phalanges 0.045 + 0.026 + 0.020 along +x.
  ExpectNear(pose.world_from_fingertip[1].translation(), Vector3d(0.181, 0.030, 0.0));
  // Thumb: CMC at (0.025, 0.025, -0.01), 45 degrees in the palm plane, 0.046 + 0.033 + 0.026.
  const double l = 0.105, c = std::sqrt(0.5);
  ExpectNear(pose.world_from_fingertip[0].translation(),
             Vector3d(0.025 + l * c, 0.025 + l * c, -0.010));
  ASSERT_EQ(pose.segments.size(), 16u);
  EXPECT_EQ(pose.segments[0].name, "palm");
  EXPECT_EQ(pose.segments[1].name, "thumb_proximal");
  EXPECT_EQ(pose.segments[15].name, "pinky_distal");
  ExpectNear(pose.Find("palm")->world_from_segment.translation(), Vector3d(0.0475, 0, 0));
}

TEST(HandModel, FlexionCurlsTowardsThePalm) {
  HandModel model;
  HandJoints j;
  j.flexion[0] = {kPi / 2, 0.0, 0.0};  // index MCP at 90 degrees: finger points along -z
  ExpectNear(model.PoseInPalm(j).world_from_fingertip[1].translation(),
             Vector3d(0.090, 0.030, -0.091));
  j.flexion[0] = {kPi / 2, kPi / 2, 0.0};  // and PIP at 90: middle and distal point back (-x)
  const HandPose pose = model.PoseInPalm(j);
  ExpectNear(pose.world_from_fingertip[1].translation(), Vector3d(0.090 - 0.046, 0.030, -0.045));
  // The middle phalanx frame sits at the PIP joint with x along the phalanx.
  const HandSegment* mid = pose.Find("index_middle");
  ASSERT_NE(mid, nullptr);
  ExpectNear(mid->world_from_segment.translation(), Vector3d(0.090, 0.030, -0.045));
  ExpectNear(mid->world_from_segment.linear() * Vector3d::UnitX(), Vector3d(-1, 0, 0));
}

TEST(HandModel, ThumbOppositionTurnsFlexionAcrossThePalm) {
  HandModel model;
  HandJoints j;
  j.thumb_rotation = kPi / 2;
  j.thumb_mcp = kPi / 2;
  const double c = std::sqrt(0.5);
  // Metacarpal along (c, c, 0); after a 90-degree roll the proximal and distal phalanges flex
  // towards (c, -c, 0), across the palm towards the fingers.
  const Vector3d expected =
      Vector3d(0.025, 0.025, -0.010) + 0.046 * Vector3d(c, c, 0) + 0.059 * Vector3d(c, -c, 0);
  ExpectNear(model.PoseInPalm(j).world_from_fingertip[0].translation(), expected);
}

TEST(HandModel, AbductionSpreadsIndexTowardsThumb) {
  HandModel model;
  HandJoints j;
  j.middle_index_abduction = kPi / 2;
  ExpectNear(model.PoseInPalm(j).world_from_fingertip[1].translation(),
             Vector3d(0.090, 0.030 + 0.091, 0.0));
}

TEST(HandModel, WorldChainOfEquation24) {
  HandModel model;
  HandJoints j;
  j.flexion[1] = {0.3, 0.5, 0.2};
  Eigen::Isometry3d world_from_receiver =
      Eigen::Translation3d(0.4, -0.2, 1.0) * Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized());
  const HandPose world = model.Pose(j, world_from_receiver);
  const HandPose palm = model.PoseInPalm(j);
  // receiver_from_palm: the receiver sits at (0.05, 0, 0.025) in the palm frame.
  const Eigen::Isometry3d world_from_palm =
      world_from_receiver * Eigen::Translation3d(-0.05, 0.0, -0.025);
  for (int f = 0; f < kNumFingers; ++f) {
    ExpectNear(world.world_from_fingertip[f].translation(),
               world_from_palm * palm.world_from_fingertip[f].translation(), 1e-12);
  }
  // Middle-finger tip by hand: MCP (0.095, 0.01, 0), flexions 0.3, 0.8, 1.0 cumulative.
  const Vector3d tip_palm = Vector3d(0.095, 0.010, 0.0) +
                            0.049 * Vector3d(std::cos(0.3), 0, -std::sin(0.3)) +
                            0.031 * Vector3d(std::cos(0.8), 0, -std::sin(0.8)) +
                            0.022 * Vector3d(std::cos(1.0), 0, -std::sin(1.0));
  ExpectNear(world.world_from_fingertip[2].translation(), world_from_palm * tip_palm, 1e-12);
}

TEST(HandModel, ScaleMultipliesEveryLength) {
  HandModelOptions o;
  o.scale = 1.2;
  HandModel big(o), ref;
  HandJoints j;
  j.flexion[2] = {0.4, 0.9, 0.3};
  j.thumb_rotation = 0.5;
  j.thumb_mcp = 0.4;
  const auto a = big.Pose(j, Eigen::Isometry3d::Identity());
  const auto b = ref.Pose(j, Eigen::Isometry3d::Identity());
  for (int f = 0; f < kNumFingers; ++f) {
    // Same joint angles: every point in the receiver frame scales by 1.2.
    ExpectNear(a.world_from_fingertip[f].translation(),
               1.2 * b.world_from_fingertip[f].translation(), 1e-12);
  }
}

TEST(HandModel, GloveDecoding22And18) {
  std::vector<double> a22(22);
  for (int i = 0; i < 22; ++i) a22[i] = 0.01 * (i + 1);
  const HandJoints j = JointsFromGlove(a22, {});
  EXPECT_DOUBLE_EQ(j.thumb_rotation, 0.01);
  EXPECT_DOUBLE_EQ(j.flexion[0][2], 0.07);  // index DIP = sensor 6
  EXPECT_DOUBLE_EQ(j.flexion[1][0], 0.08);  // middle MCP = sensor 7
  EXPECT_DOUBLE_EQ(j.middle_index_abduction, 0.11);
  EXPECT_DOUBLE_EQ(j.flexion[3][1], 0.17);  // pinky PIP = sensor 16
  EXPECT_DOUBLE_EQ(j.wrist_yaw, 0.22);
  const auto back = GloveFromJoints(j);
  for (int i = 0; i < 22; ++i) EXPECT_DOUBLE_EQ(back[i], a22[i]);

  std::vector<double> a18(18, 0.0);
  a18[7] = 1.0;  // middle PIP
  const HandJoints k = JointsFromGlove(a18, {});
  EXPECT_DOUBLE_EQ(k.flexion[1][1], 1.0);
  EXPECT_NEAR(k.flexion[1][2], 0.32 + 0.17, 1e-15);  // coupled DIP
  HandModelOptions lin;
  lin.distal_coupling = DistalCoupling::kLinear;
  EXPECT_NEAR(JointsFromGlove(a18, lin).flexion[1][2], 2.0 / 3.0, 1e-15);
}

TEST(HandModel, BadGloveRecords) {
  EXPECT_THROW(JointsFromGlove(std::vector<double>(21, 0.0), {}), Error);
  EXPECT_THROW(JointsFromGlove({}, {}), Error);
  std::vector<double> a(22, 0.0);
  a[5] = std::numeric_limits<double>::quiet_NaN();
  try {
    JointsFromGlove(a, {}, "row 7");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("row 7"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("angle 5"), std::string::npos);
  }
  HandModelOptions bad;
  bad.scale = 0.0;
  EXPECT_FALSE(bad.Check().empty());
  EXPECT_THROW(HandModel{bad}, Error);
}

}  // namespace
}  // namespace pbdvr::hand
