// The Nomad 200 base carrying the Manus: hand-computed mount poses, the unicycle model against
// its closed form and a fine Euler integration, the folded posture inside the footprint, and
// fold-in / fold-out interpolation within limits.

#include "pbdvr/robot/mobile/mobile_base.h"

#include <cmath>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/robot/arm/kinematics.h"
#include "testing/temp_dir.h"

namespace pbdvr::robot {
namespace {

// A base file with the speed's old key name: the error names the new one.
TEST(MobileBase, OldSpeedKeyNamesTheNewOne) {
  testing::TempDir d;
  std::string text =
      testing::ReadText(std::string(PBDVR_SOURCE_DIR) + "/datasets/robots/nomad200.json");
  const std::string key = "\"max_speed_m_s\"";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "\"max_speed_mps\"");
  testing::WriteText(d.Path("old.json"), text);
  try {
    LoadMobileBase(d.Path("old.json"));
    ADD_FAILURE() << "the old key was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              d.Path("old.json") + ": 'max_speed_mps' was renamed 'max_speed_m_s'");
  }
}

TEST(MobileBase, LoadsNomad200) {
  const MobileBaseModel base = LoadMobileBase("nomad200");
  EXPECT_EQ(base.name, "nomad200");
  EXPECT_EQ(base.drive, "synchronous");
  EXPECT_DOUBLE_EQ(base.radius_m, 0.25);  // 0.50 m diameter
  EXPECT_DOUBLE_EQ(base.height_m, 0.80);
  EXPECT_DOUBLE_EQ(base.footprint_radius_m, 0.25);
  EXPECT_NEAR(base.max_turn_rate_rad_s, 45 * M_PI / 180, 1e-12);
  EXPECT_EQ(base.arm_model, "manus");
  EXPECT_EQ(base.folded_q.size(), 6);
  EXPECT_NEAR(base.base_from_arm.translation().z(), 0.80, 1e-12);  // on the turret top
  EXPECT_EQ(CheckMobileBaseName("nomad200"), "");
  const std::string why = CheckMobileBaseName("hovercraft");
  EXPECT_EQ(why, "unknown mobile base 'hovercraft' (known: nomad200; or give a model file)");
  try {
    LoadMobileBase("hovercraft");
    ADD_FAILURE();
  } catch (const UsageError&) {
    ADD_FAILURE() << "a library throws Error, not UsageError";
  } catch (const Error& e) {
    EXPECT_EQ(e.what(), why);
  }
}

TEST(MobileBase, ArmIsCarriedByTheBase) {
  const MobileBaseModel base = LoadMobileBase("nomad200");
  const RobotModel arm = LoadRobotModel(base.arm_model);
  // Base at (1, 2) turned 90 deg: the mount 0.08 m ahead is at (1, 2.08), 0.8 m up.
  const BasePose pose{1.0, 2.0, M_PI / 2};
  const Eigen::Isometry3d w = WorldFromArmBase(base, pose);
  EXPECT_NEAR((w.translation() - Eigen::Vector3d(1.0, 2.08, 0.8)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((w.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
  // Moving and turning the base moves the tool rigidly with it.
  const Eigen::VectorXd q = base.ready_q;
  const Eigen::Isometry3d tool0 = WorldFromTool(base, arm, {0, 0, 0}, q);
  const Eigen::Isometry3d tool1 = WorldFromTool(base, arm, pose, q);
  const Eigen::Isometry3d expected = WorldFromBase(pose) * tool0;
  EXPECT_NEAR((tool1.matrix() - expected.matrix()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((tool0.matrix() - (base.base_from_arm * ForwardKinematics(arm, q)).matrix()).norm(),
              0.0, 1e-12);
}

TEST(MobileBase, UnicycleMatchesClosedFormAndEuler) {
  const BasePose straight = UnicycleStep({1, 1, 0}, 0.5, 0.0, 2.0);
  EXPECT_NEAR(straight.x_m, 2.0, 1e-12);
  EXPECT_NEAR(straight.y_m, 1.0, 1e-12);
  // A quarter circle of radius 1 to the left: from the origin facing +x to (1, 1) facing +y.
  const BasePose arc = UnicycleStep({0, 0, 0}, M_PI / 2, M_PI / 2, 1.0);
  EXPECT_NEAR(arc.x_m, 1.0, 1e-12);
  EXPECT_NEAR(arc.y_m, 1.0, 1e-12);
  EXPECT_NEAR(arc.yaw_rad, M_PI / 2, 1e-12);
  // Fine explicit Euler integration of x' = v cos, y' = v sin, yaw' = omega.
  BasePose e{0.3, -0.2, 0.7};
  const double v = 0.4, w = -0.9, t = 1.7;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    e.x_m += v * std::cos(e.yaw_rad) * t / n;
    e.y_m += v * std::sin(e.yaw_rad) * t / n;
    e.yaw_rad += w * t / n;
  }
  const BasePose exact = UnicycleStep({0.3, -0.2, 0.7}, v, w, t);
  EXPECT_NEAR(exact.x_m, e.x_m, 1e-5);
  EXPECT_NEAR(exact.y_m, e.y_m, 1e-5);
  EXPECT_NEAR(exact.yaw_rad, e.yaw_rad, 1e-9);
  // Turning on the spot (synchronous drive).
  const BasePose spin = UnicycleStep({2, 3, 0}, 0.0, 1.0, 0.5);
  EXPECT_NEAR(spin.x_m, 2.0, 1e-12);
  EXPECT_NEAR(spin.yaw_rad, 0.5, 1e-12);
}

TEST(MobileBase, FoldedPostureInsideFootprint) {
  const MobileBaseModel base = LoadMobileBase("nomad200");
  const RobotModel arm = LoadRobotModel(base.arm_model);
  const double folded = ArmHorizontalExtent(base, arm, base.folded_q);
  EXPECT_LE(folded, base.footprint_radius_m);
  EXPECT_GT(ArmHorizontalExtent(base, arm, base.ready_q), folded);
  // Independent check: every link origin and the tool, by FK, lie within that extent.
  for (const auto& f : LinkFrames(arm, base.folded_q)) {
    EXPECT_LE((base.base_from_arm * f.translation()).head<2>().norm(), folded);
  }
  const Eigen::Vector3d tool =
      (base.base_from_arm * ForwardKinematics(arm, base.folded_q)).translation();
  EXPECT_LE(tool.head<2>().norm(), folded);
  EXPECT_GT(tool.z(), base.height_m);  // above the turret top
  EXPECT_TRUE(((base.folded_q.array() >= arm.Lower().array()) &&
               (base.folded_q.array() <= arm.Upper().array()))
                  .all());
}

TEST(MobileBase, FoldInterpolationChecksLimits) {
  const MobileBaseModel base = LoadMobileBase("nomad200");
  const RobotModel arm = LoadRobotModel(base.arm_model);
  const JointMotion out = InterpolateJoints(arm, base.folded_q, base.ready_q, 10);
  ASSERT_EQ(out.q.size(), 11u);
  EXPECT_TRUE(out.within_limits);
  EXPECT_NEAR((out.q.front() - base.folded_q).norm(), 0.0, 1e-15);
  EXPECT_NEAR((out.q.back() - base.ready_q).norm(), 0.0, 1e-15);
  EXPECT_NEAR((out.q[5] - 0.5 * (base.folded_q + base.ready_q)).norm(), 0.0, 1e-12);
  const Eigen::VectorXd dq = (base.ready_q - base.folded_q).cwiseAbs();
  EXPECT_NEAR(out.duration_s, (dq.array() / arm.MaxVelocity().array()).maxCoeff(), 1e-12);
  Eigen::VectorXd beyond = base.ready_q;
  beyond[1] = arm.Upper()[1] + 0.5;  // shoulder past its limit
  const JointMotion bad = InterpolateJoints(arm, base.folded_q, beyond, 10);
  EXPECT_FALSE(bad.within_limits);
  EXPECT_GT(bad.first_violation, 0);
  EXPECT_THROW(InterpolateJoints(arm, base.folded_q, Eigen::VectorXd::Zero(3), 10), Error);
}

}  // namespace
}  // namespace pbdvr::robot
