#include "pbdvr/robot/arm/kinematics.h"
#include "testing/library_error.h"

#include <fstream>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/random.h"
#include "testing/temp_dir.h"

namespace pbdvr::robot {
namespace {

Eigen::VectorXd RandomJoints(const RobotModel& m, Rng& rng) {
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    q[i] =
        rng.Uniform(m.joints[static_cast<size_t>(i)].lower, m.joints[static_cast<size_t>(i)].upper);
  }
  return q;
}

TEST(Kinematics, Puma560AtZeroMatchesTheHandComputedPose) {
  // Standard DH at q = 0: the tool is at (a2 + a3, -d3, d4) from the shoulder with the base's
  // orientation (Corke, "Robotics, Vision and Control", the Puma 560 example).
  const RobotModel m = LoadRobotModel("puma560");
  const Eigen::Isometry3d t = ForwardKinematics(m, Eigen::VectorXd::Zero(6));
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(0.4521, -0.15005, 0.6718 + 0.4318), 1e-9))
      << t.translation().transpose();
  EXPECT_TRUE(t.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-9)) << t.linear();
  // Waist at 90 degrees turns the whole arm about z.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[0] = M_PI / 2;
  EXPECT_TRUE(ForwardKinematics(m, q).translation().isApprox(
      Eigen::Vector3d(0.15005, 0.4521, 0.6718 + 0.4318), 1e-9));
}

TEST(Kinematics, ManusMatchesHandComputedPoses) {
  const RobotModel m = LoadRobotModel("manus");
  // q = 0: Rx(90) Tx(0.43) Rx(90) Tz(0.40) Rx(-90) Rx(90) then the 0.12 m tool: the forearm
  // hangs down, the tool z axis is -z.
  Eigen::Isometry3d t = ForwardKinematics(m, Eigen::VectorXd::Zero(6));
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(0.43, 0, 0.35 - 0.40 - 0.12), 1e-9))
      << t.translation().transpose();
  EXPECT_TRUE(t.linear().isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), 1e-9));
  // Shoulder at 90 deg: upper arm straight up (0.43 m), forearm and tool along +x.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[1] = M_PI / 2;
  t = ForwardKinematics(m, q);
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(0.40 + 0.12, 0, 0.35 + 0.43), 1e-9))
      << t.translation().transpose();
  EXPECT_TRUE(t.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-9));
}

TEST(Kinematics, SpiderMatchesHandComputedPoses) {
  const RobotModel m = LoadRobotModel("spider");
  // q = 0: the alternating +-90 deg twists cancel, the arm stands straight up 0.8 + 0.8 + 0.2 m.
  Eigen::Isometry3d t = ForwardKinematics(m, Eigen::VectorXd::Zero(7));
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(0, 0, 0.3 + 1.8), 1e-9));
  EXPECT_TRUE(t.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-9));
  // Shoulder pitch (j2) at 90 deg: the whole arm horizontal along +x at shoulder height.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[1] = M_PI / 2;
  t = ForwardKinematics(m, q);
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(1.8, 0, 0.3), 1e-9))
      << t.translation().transpose();
  EXPECT_TRUE(t.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-9));
  // Elbow (j4) at 90 deg: upper arm up 0.8 m, forearm and wrist along +x.
  q.setZero();
  q[3] = M_PI / 2;
  t = ForwardKinematics(m, q);
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(1.0, 0, 1.1), 1e-9))
      << t.translation().transpose();
}

// The DH product Rz(q + offset) Tz(d) Tx(a) Rx(alpha) written out directly, independent of the
// general joint representation the models now use.
Eigen::Isometry3d DhReferenceFk(const std::string& file, const Eigen::VectorXd& q) {
  const Json j = ReadJsonFile(file);
  Eigen::Isometry3d t = PoseFromJson(j["base_from_link0"], file);
  int i = 0;
  for (const auto& jj : j["joints"]) {
    const double theta = q[i++] + jj.value("offset", 0.0) * M_PI / 180;
    const double d = jj["d"].get<double>(), a = jj["a"].get<double>();
    const double alpha = jj["alpha_deg"].get<double>() * M_PI / 180;
    Eigen::Matrix4d m;
    m << std::cos(theta), -std::sin(theta) * std::cos(alpha), std::sin(theta) * std::sin(alpha),
        a * std::cos(theta), std::sin(theta), std::cos(theta) * std::cos(alpha),
        -std::cos(theta) * std::sin(alpha), a * std::sin(theta), 0, std::sin(alpha),
        std::cos(alpha), d, 0, 0, 0, 1;
    t = t * Eigen::Isometry3d(m);
  }
  return t * PoseFromJson(j["flange_from_tool"], file);
}

TEST(Kinematics, GeneralJointsReproduceTheDhMatrix) {
  for (const char* name : {"puma560", "manus", "spider"}) {
    const RobotModel m = LoadRobotModel(name);
    Rng rng(3);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = RandomJoints(m, rng);
      const Eigen::Isometry3d ref = DhReferenceFk(m.source, q);
      EXPECT_TRUE(ForwardKinematics(m, q).matrix().isApprox(ref.matrix(), 1e-12)) << name;
    }
  }
}

TEST(Kinematics, PrismaticDhJointSlidesAlongZWithAFixedTheta) {
  RobotModel m;
  m.name = "slider";
  Joint j = DhJoint("slide", true, 0.1, 0.0, 0.2, M_PI / 2);
  j.lower = 0;
  j.upper = 1;
  m.joints.push_back(j);
  Eigen::VectorXd q(1);
  q[0] = 0.3;
  // Rz(90) Tz(0.3 + 0.2) Tx(0.1): x is turned onto y.
  EXPECT_TRUE(ForwardKinematics(m, q).translation().isApprox(Eigen::Vector3d(0, 0.1, 0.5), 1e-12));
  const Eigen::MatrixXd jac = Jacobian(m, q);
  EXPECT_TRUE(jac.col(0).isApprox((Eigen::VectorXd(6) << 0, 0, 1, 0, 0, 0).finished(), 1e-12));
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  for (const char* name : {"puma560", "manus", "spider", "puma560.urdf", "puma560+barrett"}) {
    const RobotModel m = LoadRobotModel(name);
    Rng rng(11);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = RandomJoints(m, rng);
      const Eigen::MatrixXd jac = Jacobian(m, q);
      const Eigen::Isometry3d t0 = ForwardKinematics(m, q);
      const double h = 1e-6;
      for (int i = 0; i < m.dof(); ++i) {
        Eigen::VectorXd qh = q;
        qh[i] += h;
        const Eigen::Isometry3d t1 = ForwardKinematics(m, qh);
        const Eigen::Vector3d dp = (t1.translation() - t0.translation()) / h;
        const Eigen::AngleAxisd aa(t1.linear() * t0.linear().transpose());
        const Eigen::Vector3d dw = aa.axis() * aa.angle() / h;
        EXPECT_TRUE(dp.isApprox(jac.col(i).head<3>(), 1e-4) || dp.norm() < 1e-8) << name << i;
        EXPECT_TRUE(dw.isApprox(jac.col(i).tail<3>(), 1e-4)) << name << i;
      }
    }
  }
}

TEST(Kinematics, GeneralJointJacobianMatchesFiniteDifferences) {
  // Random origins on both sides of the motion, random axes, revolute and prismatic mixed.
  Rng rng(17);
  // Drawn axis (z, y, x), angle, then z, y, x of the origin: GCC's order when these were
  // unsequenced call arguments, so the robot stays the one the test was written with.
  auto random_pose = [&rng] {
    const Eigen::Vector3d axis = rng.NormalVector3().normalized();
    const double angle = rng.Uniform(-M_PI, M_PI);
    const double z = rng.Uniform(0, 0.4);
    const double y = rng.Uniform(-0.3, 0.3);
    const double x = rng.Uniform(-0.3, 0.3);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    t.translation() = Eigen::Vector3d(x, y, z);
    return t;
  };
  RobotModel m;
  m.name = "random";
  m.base_from_link0 = random_pose();
  m.flange_from_tool = random_pose();
  for (int i = 0; i < 6; ++i) {
    Joint j;
    j.prismatic = i % 3 == 1;
    j.parent_from_origin = random_pose();
    j.origin_from_child = random_pose();
    j.axis = rng.NormalVector3().normalized();
    j.offset = rng.Uniform(-0.2, 0.2);
    j.lower = -1;
    j.upper = 1;
    m.joints.push_back(j);
  }
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = RandomJoints(m, rng);
    const Eigen::MatrixXd jac = Jacobian(m, q);
    const Eigen::Isometry3d t0 = ForwardKinematics(m, q);
    const double h = 1e-6;
    for (int i = 0; i < m.dof(); ++i) {
      Eigen::VectorXd qh = q;
      qh[i] += h;
      const Eigen::Isometry3d t1 = ForwardKinematics(m, qh);
      const Eigen::Vector3d dp = (t1.translation() - t0.translation()) / h;
      const Eigen::AngleAxisd aa(t1.linear() * t0.linear().transpose());
      const Eigen::Vector3d dw = aa.axis() * aa.angle() / h;
      EXPECT_LT((dp - jac.col(i).head<3>()).norm(), 1e-5) << i;
      EXPECT_LT((dw - jac.col(i).tail<3>()).norm(), 1e-5) << i;
    }
  }
}

TEST(Kinematics, IkRoundTripsForwardKinematicsWithinLimits) {
  for (const char* name : {"puma560", "manus", "spider"}) {
    const RobotModel m = LoadRobotModel(name);
    Rng rng(5);
    IkOptions o;
    o.restarts = 20;
    int solved = 0;
    const int trials = 20;
    for (int trial = 0; trial < trials; ++trial) {
      const Eigen::VectorXd q_true = RandomJoints(m, rng);
      const Eigen::Isometry3d target = ForwardKinematics(m, q_true);
      const IkResult r = SolveIk(m, target, m.Home(), o);
      ASSERT_EQ(r.q.size(), m.dof());
      EXPECT_TRUE((r.q.array() >= m.Lower().array() - 1e-12).all()) << name;
      EXPECT_TRUE((r.q.array() <= m.Upper().array() + 1e-12).all()) << name;
      if (r.converged) {
        ++solved;
        const Eigen::Isometry3d got = ForwardKinematics(m, r.q);
        EXPECT_LT((got.translation() - target.translation()).norm(), 1e-4);
      }
    }
    // Every target is reachable by construction; DLS with restarts must find nearly all.
    EXPECT_GE(solved, trials - 1) << name;
  }
}

TEST(Kinematics, UnreachableTargetIsReportedNotFaked) {
  const RobotModel m = LoadRobotModel("puma560");
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3, 0, 0.5);
  IkOptions o;
  o.restarts = 2;
  const IkResult r = SolveIk(m, far, m.Home(), o, true);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.position_error_m, 1.0);
}

TEST(Model, BadModelsAreClearErrors) {
  EXPECT_EQ(pbdvr::testing::LibraryErrorOf([] { LoadRobotModel("no-such-robot"); }),
            CheckRobotName("no-such-robot"));
  const pbdvr::testing::TempDir dir;
  const std::string path = dir.Path("bad-robot.json");
  std::ofstream(path)
      << R"({"joints": [{"a": 0, "alpha_deg": 0, "d": 0, "lower": 10, "upper": -10}]})";
  EXPECT_THROW(LoadRobotModel(path), Error);
  std::ofstream(path) << R"({"joints": []})";
  EXPECT_THROW(LoadRobotModel(path), Error);
  std::ofstream(path) << "{not json";
  EXPECT_THROW(LoadRobotModel(path), Error);
}

}  // namespace
}  // namespace pbdvr::robot
