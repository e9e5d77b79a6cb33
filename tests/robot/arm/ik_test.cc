// Redundancy (null space) of the 7-DOF Spider arm and IK along whole trajectories.
#include <cmath>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/robot/arm/ik_trajectory.h"
#include "pbdvr/robot/arm/kinematics.h"
#include "pbdvr/robot/sim/simulate.h"

namespace pbdvr::robot {
namespace {

Eigen::VectorXd RandomQ(const RobotModel& m, Rng& rng, double fraction = 1.0) {
  const Eigen::VectorXd mid = m.Home(), half = 0.5 * (m.Upper() - m.Lower());
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i) q[i] = mid[i] + fraction * half[i] * rng.Uniform(-1, 1);
  return q;
}

// Largest |q - mid| / half-range over the joints: 1 at a limit, 0 at mid-range.
double LimitCloseness(const RobotModel& m, const Eigen::VectorXd& q) {
  return ((q - m.Home()).cwiseQuotient(0.5 * (m.Upper() - m.Lower()))).cwiseAbs().maxCoeff();
}

// sum 1 / (1 - d_i^2), d_i the normalised distance from mid-range: 7 at mid-range, unbounded at
// a limit.
double LimitCost(const RobotModel& m, const Eigen::VectorXd& q) {
  const Eigen::ArrayXd d = ((q - m.Home()).cwiseQuotient(0.5 * (m.Upper() - m.Lower()))).array();
  return (1.0 / (1.0 - d.square())).sum();
}

TEST(NullSpace, ProjectedMotionLeavesTheToolPoseUnchanged) {
  const RobotModel m = LoadRobotModel("spider");
  Rng rng(4);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = RandomQ(m, rng, 0.8);
    const Eigen::MatrixXd jac = Jacobian(m, q);
    const Eigen::MatrixXd n = NullSpaceProjector(jac);
    EXPECT_LT((jac * n).norm(), 1e-9);
    EXPECT_LT((n * n - n).norm(), 1e-9);  // a projector
    Eigen::VectorXd z(7);
    for (int i = 0; i < 7; ++i) z[i] = rng.Uniform(-1, 1);
    const Eigen::VectorXd dq = n * z;
    ASSERT_GT(dq.norm(), 1e-3);  // 7 joints, 6 constraints: a one-dimensional null space
    const Eigen::Isometry3d t0 = ForwardKinematics(m, q);
    for (double eps : {1e-2, 1e-3}) {
      const Eigen::Isometry3d t1 = ForwardKinematics(m, q + eps * dq / dq.norm());
      // Second order in the step: the first-order change is zero by construction.
      EXPECT_LT((t1.translation() - t0.translation()).norm(), 20 * eps * eps);
      EXPECT_LT(Eigen::AngleAxisd(t1.linear() * t0.linear().transpose()).angle(), 20 * eps * eps);
    }
    // While a joint-space move of the same size that is not in the null space moves the tool.
    const Eigen::VectorXd across = (Eigen::MatrixXd::Identity(7, 7) - n) * z;
    const Eigen::Isometry3d t2 = ForwardKinematics(m, q + 1e-2 * across / across.norm());
    EXPECT_GT((t2.translation() - t0.translation()).norm() +
                  Eigen::AngleAxisd(t2.linear() * t0.linear().transpose()).angle(),
              1e-3);
  }
}

TEST(NullSpace, SpiderIkEndsNearerMidRangeThanWithoutIt) {
  const RobotModel m = LoadRobotModel("spider");
  Rng rng(8);
  IkOptions with, without;
  without.null_space_gain = 0.0;
  with.max_iterations = without.max_iterations = 400;
  with.restarts = without.restarts = 0;
  int better = 0, solved = 0;
  double closer_to_limit_a = 0, closer_to_limit_b = 0;
  const int trials = 20;
  for (int trial = 0; trial < trials; ++trial) {
    // A posture near the limits and a target near it: plain DLS stays close to the seed.
    const Eigen::VectorXd q_true = RandomQ(m, rng, 0.85);
    const Eigen::Isometry3d target = ForwardKinematics(m, q_true);
    Eigen::VectorXd seed = q_true;
    for (int i = 0; i < 7; ++i) seed[i] += rng.Uniform(-0.05, 0.05);
    seed = seed.cwiseMax(m.Lower()).cwiseMin(m.Upper());
    const IkResult a = SolveIk(m, target, seed, with);
    const IkResult b = SolveIk(m, target, seed, without);
    ASSERT_TRUE(b.converged);
    if (!a.converged) continue;
    ++solved;
    // Both reach the target to tolerance...
    EXPECT_LT((ForwardKinematics(m, a.q).translation() - target.translation()).norm(), 1e-4);
    // ...and never leave the limits.
    EXPECT_TRUE((a.q.array() >= m.Lower().array()).all() &&
                (a.q.array() <= m.Upper().array()).all());
    // The criterion the null-space term descends, and the nearest limit.
    if (LimitCost(m, a.q) < LimitCost(m, b.q) - 1e-9) ++better;
    closer_to_limit_a = std::max(closer_to_limit_a, LimitCloseness(m, a.q));
    closer_to_limit_b = std::max(closer_to_limit_b, LimitCloseness(m, b.q));
  }
  EXPECT_GE(solved, trials - 1);
  EXPECT_LT(closer_to_limit_a, closer_to_limit_b);
  EXPECT_GE(better, solved - 1) << "null-space term should pull towards mid-range";
}

TEST(NullSpace, NonRedundantTaskIsUnaffected) {
  // A 6-DOF full-pose task has no null space: the option must not change the answer.
  const RobotModel m = LoadRobotModel("puma560");
  Rng rng(2);
  IkOptions with, without;
  without.null_space_gain = 0.0;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q_true = RandomQ(m, rng, 0.7);
    const Eigen::Isometry3d target = ForwardKinematics(m, q_true);
    const IkResult a = SolveIk(m, target, m.Home(), with);
    const IkResult b = SolveIk(m, target, m.Home(), without);
    EXPECT_EQ(a.converged, b.converged);
    EXPECT_TRUE(a.q.isApprox(b.q, 1e-12));
  }
}

// A horizontal circle of radius r about `centre`, tool pointing down.
std::vector<Eigen::Isometry3d> Circle(const Eigen::Vector3d& centre, double r, int n) {
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / (n - 1);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = ToolDown().toRotationMatrix();
    t.translation() = centre + r * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    poses.push_back(t);
  }
  return poses;
}

TEST(IkTrajectory, SmoothCircleHasNoFlipsAndStaysWithinLimits) {
  struct Case {
    const char* robot;
    Eigen::Vector3d centre;
    double radius;
  };
  for (const Case& c :
       {Case{"puma560", {0.5, 0.0, 0.3}, 0.15}, Case{"manus", {0.5, 0.0, 0.0}, 0.12},
        Case{"spider", {1.0, 0.0, 0.6}, 0.3}}) {
    const RobotModel m = LoadRobotModel(c.robot);
    const auto poses = Circle(c.centre, c.radius, 200);
    std::vector<double> t_s;
    for (size_t k = 0; k < poses.size(); ++k) t_s.push_back(0.05 * static_cast<double>(k));
    IkTrajectoryOptions o;
    o.max_joint_step_rad = 0.2;
    // Start from a converged solution of the first waypoint.
    IkOptions first;
    first.restarts = 30;
    const IkResult start = SolveIk(m, poses[0], m.Home(), first);
    ASSERT_TRUE(start.converged) << c.robot;
    const IkTrajectoryResult r = SolveIkTrajectory(m, poses, start.q, o, t_s);
    EXPECT_TRUE(r.ok()) << c.robot << ": " << r.summary;
    EXPECT_TRUE(r.flips.empty()) << r.summary;
    EXPECT_TRUE(r.unreachable.empty()) << r.summary;
    ASSERT_EQ(r.q.size(), poses.size());
    for (size_t k = 0; k < r.q.size(); ++k) {
      ASSERT_TRUE((r.q[k].array() >= m.Lower().array()).all()) << c.robot << " waypoint " << k;
      ASSERT_TRUE((r.q[k].array() <= m.Upper().array()).all()) << c.robot << " waypoint " << k;
      EXPECT_LT((ForwardKinematics(m, r.q[k]).translation() - poses[k].translation()).norm(), 1e-4);
      // Independent check of the flip flag: neighbouring solutions are close.
      if (k > 0) {
        EXPECT_LE((r.q[k] - r.q[k - 1]).cwiseAbs().maxCoeff(), 0.2) << c.robot << " " << k;
      }
    }
  }
}

TEST(IkTrajectory, SpiderUsesItsRedundancyToStayAwayFromLimits) {
  const RobotModel m = LoadRobotModel("spider");
  const auto poses = Circle({1.0, 0.0, 0.6}, 0.3, 200);
  IkOptions first;
  first.restarts = 30;
  const Eigen::VectorXd start = SolveIk(m, poses[0], m.Home(), first).q;
  IkTrajectoryOptions with, without;
  with.max_joint_step_rad = without.max_joint_step_rad = 0.2;
  without.ik.null_space_gain = 0;
  const auto a = SolveIkTrajectory(m, poses, start, with);
  const auto b = SolveIkTrajectory(m, poses, start, without);
  ASSERT_TRUE(a.ok()) << a.summary;
  ASSERT_TRUE(b.ok()) << b.summary;
  double cost_a = 0, cost_b = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    cost_a += LimitCost(m, a.q[k]);
    cost_b += LimitCost(m, b.q[k]);
  }
  EXPECT_LT(cost_a, cost_b);
  // Towards the end of the circle the posture has settled nearer mid-range.
  EXPECT_LT(LimitCloseness(m, a.q.back()), LimitCloseness(m, b.q.back()));
}

TEST(IkTrajectory, FlagsUnreachableFlipsAndSpeed) {
  const RobotModel m = LoadRobotModel("puma560");
  auto poses = Circle({0.5, 0.0, 0.3}, 0.15, 20);
  poses[7].translation() = Eigen::Vector3d(3, 0, 0.3);  // out of reach
  IkTrajectoryOptions o;
  o.ik.restarts = 2;
  IkOptions first;
  first.restarts = 30;
  const Eigen::VectorXd seed = SolveIk(m, poses[0], m.Home(), first).q;
  IkTrajectoryResult r = SolveIkTrajectory(m, poses, seed, o);
  ASSERT_EQ(r.unreachable.size(), 1u);
  EXPECT_EQ(r.unreachable[0], 7u);
  EXPECT_FALSE(r.ok());
  // A tight flip threshold flags every step: a deliberately strict, independent count.
  poses = Circle({0.5, 0.0, 0.3}, 0.15, 20);
  o.max_joint_step_rad = 1e-6;
  r = SolveIkTrajectory(m, poses, seed, o);
  EXPECT_EQ(r.flips.size(), poses.size() - 1);
  // 20 waypoints round a 0.94 m circle in 19 ms: far above the joint speeds.
  o.max_joint_step_rad = 0.5;
  std::vector<double> t_s;
  for (size_t k = 0; k < poses.size(); ++k) t_s.push_back(1e-3 * static_cast<double>(k));
  r = SolveIkTrajectory(m, poses, seed, o, t_s);
  EXPECT_FALSE(r.too_fast.empty());
}

TEST(IkTrajectory, BadInputThrows) {
  const RobotModel m = LoadRobotModel("puma560");
  const auto poses = Circle({0.5, 0.0, 0.3}, 0.15, 5);
  IkTrajectoryOptions o;
  EXPECT_THROW(SolveIkTrajectory(m, poses, Eigen::VectorXd::Zero(5), o), Error);
  EXPECT_THROW(SolveIkTrajectory(m, poses, m.Home(), o, {0, 1, 2}), Error);
  EXPECT_THROW(SolveIkTrajectory(m, poses, m.Home(), o, {0, 1, 1, 2, 3}), Error);  // not after
  auto nan = poses;
  nan[2].translation().x() = std::nan("");
  EXPECT_THROW(SolveIkTrajectory(m, nan, m.Home(), o), Error);
  o.max_joint_step_rad = 0;
  EXPECT_THROW(SolveIkTrajectory(m, poses, m.Home(), o), Error);
}

}  // namespace
}  // namespace pbdvr::robot
