#include "pbdvr/robot/sim/simulate.h"

#include <cmath>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"

#include "pbdvr/scene/scene.h"
#include "testing/scenes.h"

namespace pbdvr::robot {
namespace {

// A straight segment in front of the Puma, 0.5 m below the shoulder, 2 s long.
std::vector<TimedPose> Line(double y0, double y1, double duration_s, int n) {
  std::vector<TimedPose> w;
  for (int k = 0; k < n; ++k) {
    const double r = static_cast<double>(k) / (n - 1);
    TimedPose p;
    p.t_s = r * duration_s;
    p.position_m = Eigen::Vector3d(0.5, y0 + r * (y1 - y0), 0.3);
    w.push_back(p);
  }
  return w;
}

TEST(Simulate, ReachableLineFollowsContinuouslyWithToolDown) {
  const RobotModel m = LoadRobotModel("puma560");
  const auto r = SimulateTrajectory({}, m, Line(-0.2, 0.2, 4.0, 41), nullptr);
  ASSERT_TRUE(r.passed) << r.failing_step;
  for (size_t k = 0; k < r.q.size(); ++k) {
    const Eigen::Isometry3d t = ForwardKinematics(m, r.q[k]);
    EXPECT_LT((t.translation() - Eigen::Vector3d(0.5, -0.2 + 0.01 * k, 0.3)).norm(), 1e-3);
    EXPECT_NEAR(t.linear().col(2).z(), -1.0, 1e-3);  // tool z points down
    if (k > 0) {
      EXPECT_LT((r.q[k] - r.q[k - 1]).cwiseAbs().maxCoeff(), 0.2) << "joint flip at " << k;
    }
  }
}

TEST(Simulate, FailsOnUnreachableAndTooFastWaypoints) {
  const RobotModel m = LoadRobotModel("puma560");
  auto far = Line(-0.2, 0.2, 4.0, 5);
  far[3].position_m = Eigen::Vector3d(2.5, 0, 0.3);
  auto r = SimulateTrajectory({}, m, far, nullptr);
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.failing_step.find("waypoint 3"), std::string::npos) << r.failing_step;
  EXPECT_NE(r.failing_step.find("unreachable"), std::string::npos) << r.failing_step;
  // The same path in 10 ms: joints cannot move that fast.
  r = SimulateTrajectory({}, m, Line(-0.4, 0.4, 0.01, 3), nullptr);
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.failing_step.find("speed"), std::string::npos) << r.failing_step;
}

TEST(Simulate, DetectsArmCollisionWithABoxOnThePath) {
  const RobotModel m = LoadRobotModel("puma560");
  scene::Scene s = testing::MakeScene("simulate", {testing::Table(0.0, 2.0, 2.0)});
  auto clear = SimulateTrajectory({}, m, Line(-0.2, 0.2, 4.0, 21), &s);
  EXPECT_TRUE(clear.passed) << clear.failing_step;
  s.objects.push_back(testing::Box("obstacle", {0.1, 0.1, 0.1}, {0.5, 0.1, 0.3},  // on the path
                                   scene::Role::kObstacle));
  const auto hit = SimulateTrajectory({}, m, Line(-0.2, 0.2, 4.0, 21), &s);
  EXPECT_FALSE(hit.passed);
  EXPECT_NE(hit.failing_step.find("obstacle"), std::string::npos) << hit.failing_step;
}

TEST(Simulate, PregraspPlanOrientationsBecomeToolOrientations) {
  // A hand with its back up (identity: z out of the back of the hand) approaches with the tool
  // pointing down; turned 90 deg about z, the tool x follows the fingers.
  Json plan = {{"format", "pbdvr pregrasp plan"},
               {"trajectory",
                {{"waypoints",
                  {{{"t", 0.0}, {"x", 0.5}, {"y", 0.0}, {"z", 0.3}},
                   {{"t", 1.0}, {"x", 0.5}, {"y", 0.1}, {"z", 0.3}}}}}},
               {"orientations",
                {{{"t", 0.0}, {"q", {1.0, 0.0, 0.0, 0.0}}},
                 {{"t", 1.0}, {"q", {std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)}}}}}};
  ASSERT_TRUE(IsPregraspPlan(plan));
  const auto w = ReadPregraspWaypoints(plan, "plan.json");
  ASSERT_EQ(w.size(), 2u);
  EXPECT_TRUE(w[0].orientation->isApprox(ToolDown()) ||
              w[0].orientation->isApprox(Eigen::Quaterniond(-ToolDown().coeffs())));
  const Eigen::Matrix3d r1 = w[1].orientation->toRotationMatrix();
  EXPECT_LT((r1.col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((r1.col(0) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
  const auto r = SimulateTrajectory({}, LoadRobotModel("puma560"), w, nullptr);
  EXPECT_TRUE(r.passed) << r.failing_step;
  plan["orientations"].erase(1);
  EXPECT_THROW(ReadPregraspWaypoints(plan, "plan.json"), Error);
}

}  // namespace
}  // namespace pbdvr::robot
