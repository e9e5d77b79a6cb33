#include "pbdvr/robot/simulate.h"

#include <gtest/gtest.h>

#include "pbdvr/scene/scene.h"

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
    if (k > 0) EXPECT_LT((r.q[k] - r.q[k - 1]).cwiseAbs().maxCoeff(), 0.2) << "joint flip at " << k;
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
  scene::Scene s;
  scene::SceneObject table;
  table.name = "table";
  table.role = scene::Role::kTable;
  table.shape = scene::Shape::kPlane;
  table.size_m = Eigen::Vector3d(2, 2, 0);
  s.objects.push_back(table);
  auto clear = SimulateTrajectory({}, m, Line(-0.2, 0.2, 4.0, 21), &s);
  EXPECT_TRUE(clear.passed) << clear.failing_step;
  scene::SceneObject box;
  box.name = "obstacle";
  box.role = scene::Role::kObstacle;
  box.shape = scene::Shape::kBox;
  box.size_m = Eigen::Vector3d(0.1, 0.1, 0.1);
  box.world_from_object.translation() = Eigen::Vector3d(0.5, 0.1, 0.3);  // on the path itself
  s.objects.push_back(box);
  const auto hit = SimulateTrajectory({}, m, Line(-0.2, 0.2, 4.0, 21), &s);
  EXPECT_FALSE(hit.passed);
  EXPECT_NE(hit.failing_step.find("obstacle"), std::string::npos) << hit.failing_step;
}

}  // namespace
}  // namespace pbdvr::robot
