// Mobile manipulation planning (thesis 3.2, Algorithm 2): analytic straight paths, equal
// arc-length sampling at constant speed, the final pose within the Manus's reach (by FK), OMPL
// replanning through a door checked by an independent dense sampling, determinism, bad input.

#include "pbdvr/robot/mobile/mobile_plan.h"
#include "testing/library_error.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "pbdvr/core/error.h"

namespace pbdvr::robot {
namespace {

std::string Source(const std::string& rel) { return fmt::format("{}/{}", PBDVR_SOURCE_DIR, rel); }

// Independent clearance: point-to-segment distances by hand, 0 inside (crossing number).
double ReferenceClearance(const FloorMap& map, const Eigen::Vector2d& p) {
  double best = 1e300;
  auto polygon = [&](const Polygon2& poly) {
    bool inside = false;
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
      const Eigen::Vector2d a = poly[j], b = poly[i];
      if ((b.y() > p.y()) != (a.y() > p.y()) &&
          p.x() < (a.x() - b.x()) * (p.y() - b.y()) / (a.y() - b.y()) + b.x()) {
        inside = !inside;
      }
      const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + s * (b - a) - p).norm());
    }
    if (inside) best = 0.0;
  };
  for (const auto& w : map.walls) polygon(w.polygon);
  for (const auto& t : map.tables) polygon(t.polygon);
  return best;
}

// A 6 x 4 m room split by a wall at x = 3 with a 1 m door at the top (y 3..4).
const char* kDoorMap = R"({"name": "door",
  "walls": [
    {"name": "south", "polygon": [[-0.1,-0.1],[6.1,-0.1],[6.1,0],[-0.1,0]]},
    {"name": "north", "polygon": [[-0.1,4],[6.1,4],[6.1,4.1],[-0.1,4.1]]},
    {"name": "west", "polygon": [[-0.1,0],[0,0],[0,4],[-0.1,4]]},
    {"name": "east", "polygon": [[6,0],[6.1,0],[6.1,4],[6,4]]},
    {"name": "divider", "polygon": [[2.9,0],[3.1,0],[3.1,3],[2.9,3]]}],
  "tables": [{"name": "t", "height_m": 0.72, "polygon": [[5,0.5],[5.8,0.5],[5.8,1.5],[5,1.5]],
              "objects": [{"name": "cube", "position": [5.15, 1.0], "size": [0.05,0.05,0.05]}]}]})";

struct Fixture {
  MobileBaseModel base = LoadMobileBase("nomad200");
  RobotModel arm = LoadRobotModel("manus");
};

TEST(MobilePlan, StraightViaPathIsTheLine) {
  Fixture f;
  const FloorMap map = ParseFloorMap(kDoorMap, "door.json");
  MobilePlanOptions o;
  o.sample_spacing_m = 0.05;
  const std::vector<Eigen::Vector2d> via = {{0.5, 1.0}, {1.0, 1.0}, {1.7, 1.0}, {2.2, 1.0}};
  const NavigationPlan nav =
      PlanNavigation(o, map, f.base, via, {2.5, 1.0, 0.0}, nullptr, 0.0, "t");
  ASSERT_TRUE(nav.collision_free) << nav.message;
  EXPECT_TRUE(nav.replanned.empty());
  EXPECT_NEAR(nav.path_length_m, 2.0, 1e-6);
  ASSERT_EQ(nav.poses.size(), 41u);  // 2.0 m / 0.05 m + 1, no turns
  for (size_t k = 0; k < nav.poses.size(); ++k) {
    const auto& p = nav.poses[k];
    EXPECT_NEAR(p.pose.y_m, 1.0, 1e-9);
    EXPECT_NEAR(p.pose.x_m, 0.5 + 0.05 * k, 1e-6);
    EXPECT_NEAR(p.pose.yaw_rad, 0.0, 1e-9);
    EXPECT_NEAR(p.t_s, 0.05 * k / o.speed_m_s, 1e-6);
  }
  EXPECT_NEAR(nav.duration_s, 2.0 / o.speed_m_s, 1e-6);
}

TEST(MobilePlan, ResamplePolylineEqualGaps) {
  const std::vector<Eigen::Vector2d> poly = {{0, 0}, {1, 0}, {1, 0.5}};
  const auto s = ResamplePolyline(poly, 0.1);
  ASSERT_EQ(s.size(), 16u);
  EXPECT_NEAR((s[10] - Eigen::Vector2d(1, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.back() - Eigen::Vector2d(1, 0.5)).norm(), 0.0, 1e-12);
  // A length that is no multiple of the spacing: the gaps shrink to stay equal.
  const auto t = ResamplePolyline({{0, 0}, {1.03, 0}}, 0.1);
  ASSERT_EQ(t.size(), 12u);
  for (size_t k = 1; k < t.size(); ++k) EXPECT_NEAR((t[k] - t[k - 1]).norm(), 1.03 / 11, 1e-12);
}

// Poses while driving are at most `spacing` apart and travelled at exactly `speed`; turns on
// the spot run at exactly the turn rate. Returns the driving step lengths.
std::vector<double> ExpectConstantSpeed(const NavigationPlan& nav, const MobilePlanOptions& o) {
  std::vector<double> steps;
  for (size_t k = 1; k < nav.poses.size(); ++k) {
    const auto& a = nav.poses[k - 1];
    const auto& b = nav.poses[k];
    const double d = std::hypot(b.pose.x_m - a.pose.x_m, b.pose.y_m - a.pose.y_m);
    const double dt = b.t_s - a.t_s;
    EXPECT_GT(dt, 0.0) << k;
    if (d < 1e-12) {  // a turn on the spot
      EXPECT_NEAR(std::abs(b.pose.yaw_rad - a.pose.yaw_rad) / dt, o.turn_rate_rad_s, 1e-6) << k;
      continue;
    }
    steps.push_back(d);
    EXPECT_LE(d, o.sample_spacing_m + 1e-9) << k;
    EXPECT_NEAR(d / dt, o.speed_m_s, 1e-6) << k;
    EXPECT_LE(std::abs(b.pose.yaw_rad - a.pose.yaw_rad) / dt, o.turn_rate_rad_s * (1 + 1e-6)) << k;
  }
  EXPECT_GT(steps.size(), 10u);
  return steps;
}

TEST(MobilePlan, CurvedPathEqualDistancesConstantSpeed) {
  Fixture f;
  const FloorMap map = ParseFloorMap(kDoorMap, "door.json");
  MobilePlanOptions o;
  const std::vector<Eigen::Vector2d> via = {{0.5, 0.5}, {1.2, 1.6}, {2.0, 0.8}, {2.4, 2.5}};
  const NavigationPlan nav =
      PlanNavigation(o, map, f.base, via, {2.4, 3.0, 1.0}, nullptr, 0.0, "curve");
  ASSERT_TRUE(nav.collision_free) << nav.message;
  EXPECT_TRUE(nav.replanned.empty());
  // One piece (no cusps): equal arc-length gaps, so the chords differ only by the chord-versus-
  // arc deficit s^3 k^2 / 24 on the tightest bend (k about 9 / m here: 4e-4 m).
  const std::vector<double> steps = ExpectConstantSpeed(nav, o);
  const auto [lo, hi] = std::minmax_element(steps.begin(), steps.end());
  EXPECT_LT(*hi - *lo, 0.01 * o.sample_spacing_m);
  EXPECT_NEAR(*hi, nav.path_length_m / steps.size(), 1e-4);
  // The samples lie on the interpolating NURBS.
  for (const auto& p : nav.poses) {
    EXPECT_LT(nav.curve.DistanceTo({p.pose.x_m, p.pose.y_m, 0}), 2e-3);
  }
  // The heading is the tangent: each step moves along the mean heading of its ends.
  for (size_t k = 1; k + 1 < nav.poses.size(); ++k) {
    const auto& a = nav.poses[k - 1].pose;
    const auto& b = nav.poses[k + 1].pose;
    const auto& c = nav.poses[k].pose;
    if (std::hypot(c.x_m - a.x_m, c.y_m - a.y_m) < 1e-9 ||
        std::hypot(b.x_m - c.x_m, b.y_m - c.y_m) < 1e-9) {
      continue;  // turning on the spot
    }
    const double chord = std::atan2(b.y_m - a.y_m, b.x_m - a.x_m);
    EXPECT_NEAR(std::remainder(nav.poses[k].pose.yaw_rad - chord, 2 * M_PI), 0.0, 1e-9);
  }
  // Final pose: the requested heading after the turn on the spot.
  EXPECT_NEAR(std::remainder(nav.poses.back().pose.yaw_rad - 1.0, 2 * M_PI), 0.0, 1e-9);
}

TEST(MobilePlan, ReplansThroughTheDoorCollisionFree) {
  Fixture f;
  const FloorMap map = ParseFloorMap(kDoorMap, "door.json");
  MobilePlanOptions o;
  const std::vector<Eigen::Vector2d> via = {{1.0, 1.0}, {2.0, 1.2}, {4.0, 1.2}};
  const NavigationPlan nav =
      PlanNavigation(o, map, f.base, via, {4.5, 1.0, 0.0}, nullptr, 0.0, "door");
  ASSERT_TRUE(nav.collision_free) << nav.message;
  ASSERT_FALSE(nav.replanned.empty());
  // The straight interpolation crosses the divider; the plan goes through the door instead.
  double max_y = 0;
  for (const auto& p : nav.poses) max_y = std::max(max_y, p.pose.y_m);
  EXPECT_GT(max_y, 3.25);
  // Independent dense check of the linearly interpolated path (1 mm steps).
  const double need = f.base.footprint_radius_m + o.clearance_margin_m;
  for (size_t k = 1; k < nav.poses.size(); ++k) {
    const Eigen::Vector2d a(nav.poses[k - 1].pose.x_m, nav.poses[k - 1].pose.y_m);
    const Eigen::Vector2d b(nav.poses[k].pose.x_m, nav.poses[k].pose.y_m);
    const int n = std::max(1, static_cast<int>((b - a).norm() / 0.001));
    for (int m = 0; m <= n; ++m) {
      ASSERT_GT(ReferenceClearance(map, a + (b - a) * (double(m) / n)), need - 2e-3) << k;
    }
  }
  // Equal gaps within each cusp-free piece: most gaps are the full spacing.
  const std::vector<double> steps = ExpectConstantSpeed(nav, o);
  const auto full = std::count_if(steps.begin(), steps.end(),
                                  [&](double d) { return d > 0.98 * o.sample_spacing_m; });
  EXPECT_GT(full, static_cast<long>(0.8 * steps.size()));
  EXPECT_NEAR(nav.poses.back().pose.x_m, 4.5, 1e-9);
}

TEST(MobilePlan, ReplanningIsDeterministicAndSeedDependent) {
  Fixture f;
  const FloorMap map = ParseFloorMap(kDoorMap, "door.json");
  const std::vector<Eigen::Vector2d> via = {{1.0, 1.0}, {2.0, 1.2}, {4.0, 1.2}};
  MobilePlanOptions o;
  const auto a = PlanNavigation(o, map, f.base, via, {4.5, 1.0, 0.0}, nullptr, 0.0, "a");
  // Something else planned in between must not change the next plan.
  o.random_seed = 2;
  const auto other = PlanNavigation(o, map, f.base, via, {4.5, 1.0, 0.0}, nullptr, 0.0, "a");
  o.random_seed = 1;
  const auto b = PlanNavigation(o, map, f.base, via, {4.5, 1.0, 0.0}, nullptr, 0.0, "a");
  ASSERT_TRUE(a.collision_free) << a.message;
  ASSERT_TRUE(other.collision_free) << other.message;
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (size_t k = 0; k < a.poses.size(); ++k) {
    EXPECT_EQ(a.poses[k].pose.x_m, b.poses[k].pose.x_m);
    EXPECT_EQ(a.poses[k].pose.y_m, b.poses[k].pose.y_m);
    EXPECT_EQ(a.poses[k].pose.yaw_rad, b.poses[k].pose.yaw_rad);
    EXPECT_EQ(a.poses[k].t_s, b.poses[k].t_s);
  }
  // Another seed explores differently (a different path, also collision-free).
  bool differs = a.poses.size() != other.poses.size();
  for (size_t k = 0; !differs && k < a.poses.size(); ++k) {
    differs = a.poses[k].pose.x_m != other.poses[k].pose.x_m;
  }
  EXPECT_TRUE(differs);
}

MobilePlanInput TwoRoomsInput() {
  MobilePlanInput in;
  in.map = ReadFloorMap(Source("datasets/maps/two_rooms.json"));
  in.base = LoadMobileBase("nomad200");
  in.arm = LoadRobotModel("manus");
  in.approach_via = {{1.0, 3.0}, {3.0, 2.6}, {4.4, 2.0}, {5.6, 2.0}, {7.0, 2.2}, {8.2, 2.2}};
  in.object = "blue_cube";
  in.release_via = {{7.5, 1.9}, {6.0, 2.0}, {4.3, 2.0}, {2.8, 1.6}, {1.8, 1.5}};
  in.release_table = "table_a1";
  return in;
}

TEST(MobilePlan, TwoRoomsPassesAndTheArmReachesTheObject) {
  const MobilePlanInput in = TwoRoomsInput();
  MobilePlanOptions o;
  const MobilePlanResult r = PlanMobileManipulation(o, in);
  ASSERT_TRUE(r.passed) << r.summary;
  ASSERT_EQ(r.steps.size(), 12u);
  for (const auto& s : r.steps) EXPECT_EQ(s.verdict, "pass") << s.step << " " << s.detail;
  // Final approach pose faces the cube, outside table_b1, and by FK the Manus carried by the base
  // puts its tool on the cube.
  const BasePose& g = r.grasp_base_pose;
  const Eigen::Vector3d cube = in.map.FindObject("blue_cube")->position_m;
  EXPECT_NEAR(std::remainder(g.yaw_rad - std::atan2(cube.y() - g.y_m, cube.x() - g.x_m), 2 * M_PI),
              0.0, 1e-9);
  EXPECT_TRUE(IsBasePositionFree(in.map, {g.x_m, g.y_m}, 0.25, 0.05));
  EXPECT_NEAR(r.approach.poses.back().pose.x_m, g.x_m, 1e-9);
  const ArmStep* reach = nullptr;
  for (const auto& s : r.arm_steps) {
    if (s.step == 6) reach = &s;
  }
  ASSERT_NE(reach, nullptr);
  const Eigen::Isometry3d tool = WorldFromTool(in.base, in.arm, g, reach->q.back());
  EXPECT_LT((tool.translation() - cube).norm(), o.grasp_tolerance_m);
  EXPECT_LT((tool.linear() * Eigen::Vector3d::UnitZ() + Eigen::Vector3d::UnitZ()).norm(), 1e-2);
  // The release point is on table_a1 and reached by the tool.
  EXPECT_TRUE(PolygonContains(in.map.FindTable("table_a1")->polygon, r.release_point_m.head<2>()));
  const ArmStep& last_reach = r.arm_steps[r.arm_steps.size() - 2];
  EXPECT_EQ(last_reach.step, 11);
  EXPECT_LT(
      (WorldFromTool(in.base, in.arm, r.release_base_pose, last_reach.q.back()).translation() -
       r.release_point_m)
          .norm(),
      o.grasp_tolerance_m);
  // Times run on across phases.
  EXPECT_NEAR(r.release.poses.front().t_s, r.arm_steps[3].t_start_s + r.arm_steps[3].duration_s,
              1e-9);
  // Same input and seed: the same JSON.
  const MobilePlanResult again = PlanMobileManipulation(o, in);
  EXPECT_EQ(MobilePlanToJson(r, in, o).dump(), MobilePlanToJson(again, in, o).dump());
}

TEST(MobilePlan, UnreachableObjectFailsAtStep6) {
  MobilePlanInput in = TwoRoomsInput();
  in.map = ParseFloorMap(R"({"walls": [{"polygon": [[-0.1,-0.1],[9,-0.1],[9,0],[-0.1,0]]}],
    "tables": [{"name": "big", "height_m": 0.72, "polygon": [[3,1],[7,1],[7,5],[3,5]],
                "objects": [{"name": "cube", "position": [5, 3]}]}]})",
                         "big.json");
  in.approach_via = {{1.0, 0.5}, {2.0, 0.5}};
  in.object = "cube";
  in.release_via.clear();
  in.release_table.clear();
  const MobilePlanResult r = PlanMobileManipulation(MobilePlanOptions{}, in);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.failed_step, 6);
  EXPECT_EQ(r.steps[5].verdict, "fail");
  EXPECT_EQ(r.steps[6].verdict, "skipped");
  EXPECT_NE(r.summary.find("step 6"), std::string::npos) << r.summary;
}

TEST(MobilePlan, BadInputThrowsNamingTheCause) {
  MobilePlanInput in = TwoRoomsInput();
  in.approach_via[2] = {5.0, 1.0};  // inside the dividing wall
  try {
    PlanMobileManipulation(MobilePlanOptions{}, in);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("via point 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("middle_south"), std::string::npos) << e.what();
  }
  in = TwoRoomsInput();
  in.object = "green_ball";
  try {
    PlanMobileManipulation(MobilePlanOptions{}, in);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown object 'green_ball'"), std::string::npos);
  }
  in = TwoRoomsInput();
  in.approach_via.resize(1);
  EXPECT_THROW(PlanMobileManipulation(MobilePlanOptions{}, in), Error);
  in = TwoRoomsInput();
  in.release_table = "no_such_table";
  EXPECT_THROW(PlanMobileManipulation(MobilePlanOptions{}, in), Error);
  MobilePlanOptions fast;
  fast.speed_m_s = 2.0;  // the Nomad does 0.5 m/s
  const std::string why = CheckSpeedsForBase(fast, TwoRoomsInput().base);
  EXPECT_NE(why.find("mobile.speed_m_s 2 exceeds the"), std::string::npos) << why;
  EXPECT_EQ(pbdvr::testing::LibraryErrorOf([&] { PlanMobileManipulation(fast, TwoRoomsInput()); }),
            why);
  EXPECT_EQ(CheckSpeedsForBase(MobilePlanOptions{}, TwoRoomsInput().base), "");
}

}  // namespace
}  // namespace pbdvr::robot
