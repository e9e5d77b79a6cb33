#include "pbdvr/robot/repair/repair.h"

#include <gtest/gtest.h>

#include "pbdvr/nurbs/fit.h"
#include "pbdvr/scene/geometry.h"
#include "pbdvr/scene/scene.h"
#include "testing/repair_case.h"

namespace pbdvr::robot {
namespace {

using testing::BoxScene;
using testing::PathThroughBox;
using testing::RepairTiming;

// Independent check: the tool sphere's distance to the box by scene::Distance directly.
double DenseClearance(const nurbs::Curve& c, const scene::Scene& s, double radius) {
  const scene::SceneObject& box = s.Require("obstacle", "test");
  const scene::ConvexPart part = scene::ConvexParts(box).front();
  const scene::ConvexPart sphere = scene::MakeSphere(radius, Eigen::Isometry3d::Identity());
  double best = 1e9;
  for (int k = 0; k <= 4000; ++k) {
    Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
    at.translation() = c.Evaluate(c.u_min() + (c.u_max() - c.u_min()) * k / 4000.0);
    best = std::min(best, scene::Distance(sphere, at, part, box.world_from_object).distance_m);
  }
  return best;
}

TEST(Repair, CollidingSectionIsReplannedAndTheRestKept) {
  const scene::Scene s = BoxScene();
  const nurbs::Curve original = PathThroughBox();
  const RobotModel puma = LoadRobotModel("puma560");
  RepairOptions options;
  ASSERT_LT(DenseClearance(original, s, options.tool_radius_m), 0.0);  // it does collide
  const RepairResult r = RepairTrajectory(options, {}, puma, original, RepairTiming(), s);
  ASSERT_EQ(r.status, RepairStatus::kRepaired) << r.summary;
  ASSERT_EQ(r.sections.size(), 1u);
  const RepairedSection& sec = r.sections[0];
  // Collision-free by an independent dense sampling.
  EXPECT_GE(DenseClearance(r.curve, s, options.tool_radius_m), options.clearance_m - 1e-4);
  EXPECT_LT(r.min_clearance_before_m, 0.0);
  // Outside the replaced interval the curve is the demonstrated one.
  EXPECT_GT(sec.u_start, 0.05);
  EXPECT_LT(sec.u_end, 0.95);
  for (int k = 0; k <= 1000; ++k) {
    const double u = k / 1000.0;
    if (u > sec.u_start && u < sec.u_end) continue;
    EXPECT_LT((r.curve.Evaluate(u) - original.Evaluate(u)).norm(), 1e-9) << u;
  }
  // The section starts and ends on the original and is continuous there.
  EXPECT_LT((r.curve.Evaluate(sec.u_start) - original.Evaluate(sec.u_start)).norm(), 1e-9);
  EXPECT_LT((r.curve.Evaluate(sec.u_end + 1e-9) - original.Evaluate(sec.u_end)).norm(), 1e-6);
  // Re-timed at the same speed and followed by the robot without collisions.
  EXPECT_NEAR(r.trajectory.speed_m_s, 0.1, 1e-12);
  std::vector<TimedPose> w;
  for (const auto& p : r.trajectory.waypoints) w.push_back({p.t_s, p.position_m, std::nullopt});
  const SimulationResult sim = SimulateTrajectory({}, puma, w, &s);
  EXPECT_TRUE(sim.passed) << sim.failing_step;
  // Deterministic given the seed.
  const RepairResult again = RepairTrajectory(options, {}, puma, original, RepairTiming(), s);
  ASSERT_EQ(again.curve.num_control_points(), r.curve.num_control_points());
  for (int i = 0; i < r.curve.num_control_points(); ++i) {
    EXPECT_EQ(again.curve.control_points()[static_cast<size_t>(i)],
              r.curve.control_points()[static_cast<size_t>(i)]);
  }
}

TEST(Repair, CollisionFreeTrajectoryIsLeftUnchanged) {
  const scene::Scene s = BoxScene({0.5, 0.6, 0.08});  // the box is away from the path
  const nurbs::Curve original = PathThroughBox();
  const RepairResult r =
      RepairTrajectory({}, {}, LoadRobotModel("puma560"), original, RepairTiming(), s);
  EXPECT_EQ(r.status, RepairStatus::kUnchanged) << r.summary;
  EXPECT_TRUE(r.sections.empty());
  EXPECT_EQ(r.curve.knots(), original.knots());
  EXPECT_EQ(r.curve.control_points(), original.control_points());
}

TEST(Repair, StartInsideAnObstacleCannotBeRepaired) {
  const scene::Scene s = BoxScene();
  const RepairResult r = RepairTrajectory({}, {}, LoadRobotModel("puma560"),
                                          PathThroughBox({0.5, -0.01, 0.1}), RepairTiming(), s);
  EXPECT_EQ(r.status, RepairStatus::kFailed);
  EXPECT_NE(r.message.find("starts in collision"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace pbdvr::robot
