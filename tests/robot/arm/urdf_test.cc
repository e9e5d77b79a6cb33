// URDF arms (urdfdom): the bundled puma560.urdf against the DH puma560.json, chain extraction
// and the errors of bad files.
#include "pbdvr/robot/arm/urdf.h"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/robot/arm/capsules.h"
#include "pbdvr/robot/arm/kinematics.h"
#include "testing/temp_dir.h"

namespace pbdvr::robot {
namespace {

std::string UrdfScratchFile(const std::string& name, const std::string& text) {
  const std::string path = pbdvr::testing::SuiteTempPath("urdf", name);
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::string& path, const UrdfOptions& o = {}) {
  try {
    LoadUrdfRobot(path, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// root -> a -> b (revolute about z, then prismatic along x) -> c (fixed), plus an optional
// branch.
std::string SmallArm(const std::string& extra = "") {
  return R"(<?xml version="1.0"?>
<robot name="small">
  <link name="root"/>
  <link name="a"><collision><geometry><box size="0.3 0.1 0.06"/></geometry></collision></link>
  <link name="b"><collision><geometry><sphere radius="0.07"/></geometry></collision></link>
  <link name="c"/>
  <joint name="j1" type="revolute">
    <parent link="root"/><child link="a"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="2" effort="1"/>
  </joint>
  <joint name="j2" type="prismatic">
    <parent link="a"/><child link="b"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2" effort="1" velocity="0"/>
  </joint>
  <joint name="j3" type="fixed">
    <parent link="b"/><child link="c"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>)" +
         extra + "\n</robot>\n";
}

TEST(Urdf, Puma560UrdfAgreesWithTheDhModelAtRandomJoints) {
  const RobotModel dh = LoadRobotModel("puma560");
  const RobotModel urdf =
      LoadRobotModel(std::string(PBDVR_SOURCE_DIR) + "/datasets/robots/puma560.urdf");
  ASSERT_EQ(urdf.dof(), 6);
  EXPECT_EQ(urdf.name, "puma560");
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(urdf.joints[static_cast<size_t>(i)].name, dh.joints[static_cast<size_t>(i)].name);
    EXPECT_NEAR(urdf.Lower()[i], dh.Lower()[i], 1e-12);
    EXPECT_NEAR(urdf.Upper()[i], dh.Upper()[i], 1e-12);
    EXPECT_NEAR(urdf.MaxVelocity()[i], dh.MaxVelocity()[i], 1e-12);
  }
  Rng rng(21);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = rng.Uniform(dh.Lower()[i], dh.Upper()[i]);
    EXPECT_TRUE(
        ForwardKinematics(urdf, q).matrix().isApprox(ForwardKinematics(dh, q).matrix(), 1e-12));
    EXPECT_TRUE(Jacobian(urdf, q).isApprox(Jacobian(dh, q), 1e-9));
    const auto cu = RobotCapsules(urdf, q), cd = RobotCapsules(dh, q);
    ASSERT_EQ(cu.size(), cd.size());
    for (size_t k = 0; k < cu.size(); ++k) {
      EXPECT_TRUE(cu[k].a_m.isApprox(cd[k].a_m, 1e-12) || (cu[k].a_m - cd[k].a_m).norm() < 1e-12);
      EXPECT_TRUE(cu[k].b_m.isApprox(cd[k].b_m, 1e-12) || (cu[k].b_m - cd[k].b_m).norm() < 1e-12);
      EXPECT_EQ(cu[k].radius_m, cd[k].radius_m);
    }
  }
}

TEST(Urdf, SmallChainHandComputedWithFixedJointFoldedIn) {
  const std::string path = UrdfScratchFile("small.urdf", SmallArm());
  UrdfOptions o;
  o.default_max_velocity = 0.25;
  const RobotModel m = LoadUrdfRobot(path, o);
  ASSERT_EQ(m.dof(), 2);
  EXPECT_TRUE(m.joints[1].prismatic);
  EXPECT_NEAR(m.joints[0].max_velocity, 2.0, 1e-12);
  EXPECT_NEAR(m.joints[1].max_velocity, 0.25, 1e-12);   // velocity="0": the default
  EXPECT_NEAR(m.joints[0].link_radius_m, 0.05, 1e-12);  // box 0.3 x 0.1 x 0.06: half of 0.1
  EXPECT_NEAR(m.joints[1].link_radius_m, 0.07, 1e-12);  // sphere
  Eigen::VectorXd q(2);
  q << M_PI / 2, 0.1;
  // Turn 90 deg at 0.5 m height, then 0.3 + 0.1 m along the turned x (= world y), then the
  // fixed 0.1 m down.
  const Eigen::Isometry3d t = ForwardKinematics(m, q);
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(0, 0.4, 0.4), 1e-12))
      << t.translation().transpose();
  // Jacobian: revolute about z through (0,0,0.5); prismatic along world y.
  const Eigen::MatrixXd jac = Jacobian(m, q);
  EXPECT_TRUE(jac.col(0).head<3>().isApprox(Eigen::Vector3d(-0.4, 0, 0), 1e-12));
  EXPECT_TRUE(jac.col(1).head<3>().isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
}

TEST(Urdf, TipOptionChoosesTheChainInATree) {
  const std::string branch = R"(
  <link name="d"/>
  <joint name="j4" type="revolute">
    <parent link="a"/><child link="d"/>
    <origin xyz="0 0.2 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" velocity="1" effort="1"/>
  </joint>)";
  const std::string path = UrdfScratchFile("tree.urdf", SmallArm(branch));
  const std::string e = ErrorOf(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("c, d"), std::string::npos) << e;  // names the leaves
  UrdfOptions o;
  o.tip = "d";
  const RobotModel m = LoadUrdfRobot(path, o);
  ASSERT_EQ(m.dof(), 2);
  EXPECT_EQ(m.joints[1].name, "j4");
  o.tip = "c";
  EXPECT_EQ(LoadUrdfRobot(path, o).joints[1].name, "j2");
  o.tip = "nowhere";
  const std::string unknown = ErrorOf(path, o);
  EXPECT_NE(unknown.find("unknown tip link 'nowhere'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find(path), std::string::npos) << unknown;
}

TEST(Urdf, BadFilesAreOneLineErrorsNamingTheFile) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"malformed.urdf", "<robot name='x'><link name='a'>"},
      {"notrobot.urdf", "<?xml version='1.0'?><thing/>"},
      {"nochain.urdf", "<robot name='x'><link name='only'/></robot>"},
      {"fixedonly.urdf",
       "<robot name='x'><link name='a'/><link name='b'/><joint name='f' type='fixed'>"
       "<parent link='a'/><child link='b'/></joint></robot>"},
      {"floating.urdf",
       "<robot name='x'><link name='a'/><link name='b'/><joint name='f' type='floating'>"
       "<parent link='a'/><child link='b'/></joint></robot>"},
      {"badlimits.urdf",
       "<robot name='x'><link name='a'/><link name='b'/><joint name='r' type='revolute'>"
       "<parent link='a'/><child link='b'/><axis xyz='0 0 1'/>"
       "<limit lower='1' upper='-1' effort='1' velocity='1'/></joint></robot>"},
  };
  for (const auto& [name, text] : cases) {
    const std::string path = UrdfScratchFile(name, text);
    const std::string e = ErrorOf(path);
    EXPECT_NE(e.find(path), std::string::npos) << name << ": " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << name << ": " << e;
  }
  EXPECT_NE(ErrorOf("/nonexistent/dir/x.urdf").find("cannot read"), std::string::npos);
  // LoadRobotModel dispatches .urdf paths to the URDF reader.
  const std::string path =
      UrdfScratchFile("nochain2.urdf", "<robot name='x'><link name='only'/></robot>");
  EXPECT_THROW(LoadRobotModel(path), Error);
}

}  // namespace
}  // namespace pbdvr::robot
