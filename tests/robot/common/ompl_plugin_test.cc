// libpbdvr_ompl.so (pbdvr/robot/common/ompl_plugin_api.h) called directly: it loads, plans in a
// box and in SE(2) deterministically from the seeds it is given, reports no path and only the
// end check without tries, and turns OMPL's exceptions into an error string.
#include "pbdvr/robot/common/ompl_plugin_api.h"

#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "pbdvr/core/plugin.h"

namespace pbdvr::robot {
namespace {

// A box with a slab across x = 0.5 that leaves a gap at y > 0.7.
OmplBoxPlanRequest SlabBoxRequest() {
  OmplBoxPlanRequest r;
  r.lo = {0, 0, 0};
  r.hi = {1, 1, 1};
  r.start = {0.1, 0.2, 0.5};
  r.goal = {0.9, 0.2, 0.5};
  r.check_step_m = 0.01;
  r.max_iterations = 5000;
  r.sampler_seed = 11;
  r.planner_seed = 12;
  r.simplifier_seed = 13;
  r.is_valid = [](const std::array<double, 3>& p) {
    return std::abs(p[0] - 0.5) > 0.05 || p[1] > 0.7;
  };
  return r;
}

TEST(OmplPlugin, BoxPlanGoesThroughTheGapAndRepeatsItself) {
  const OmplApi& ompl = Plugin<OmplApi>();
  const OmplBoxPlanRequest request = SlabBoxRequest();
  const OmplBoxPlanResult a = ompl.plan_box(request);
  ASSERT_TRUE(a.solved) << a.error;
  EXPECT_TRUE(a.error.empty());
  ASSERT_GE(a.path.size(), 3u);  // the straight line is blocked
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.path.front()[static_cast<size_t>(i)], request.start[static_cast<size_t>(i)],
                1e-9);
    EXPECT_NEAR(a.path.back()[static_cast<size_t>(i)], request.goal[static_cast<size_t>(i)], 1e-9);
  }
  bool through_gap = false;
  for (const auto& p : a.path) {
    EXPECT_TRUE(request.is_valid(p));
    through_gap = through_gap || p[1] > 0.7;
  }
  EXPECT_TRUE(through_gap);
  const OmplBoxPlanResult b = ompl.plan_box(request);
  EXPECT_EQ(a.path, b.path);  // same seeds, same path, bit for bit
}

TEST(OmplPlugin, BoxPlanWithoutPathAndWithBadBounds) {
  OmplBoxPlanRequest walled = SlabBoxRequest();
  walled.max_iterations = 300;
  walled.is_valid = [](const std::array<double, 3>& p) { return std::abs(p[0] - 0.5) > 0.05; };
  const OmplBoxPlanResult none = Plugin<OmplApi>().plan_box(walled);
  EXPECT_FALSE(none.solved);
  EXPECT_TRUE(none.path.empty());
  EXPECT_TRUE(none.error.empty()) << none.error;
  OmplBoxPlanRequest inverted = SlabBoxRequest();
  inverted.lo = {1, 0, 0};
  inverted.hi = {0, 1, 1};
  const OmplBoxPlanResult bad = Plugin<OmplApi>().plan_box(inverted);
  EXPECT_FALSE(bad.solved);
  EXPECT_NE(bad.error.find("bound"), std::string::npos) << bad.error;
}

OmplReedsSheppRequest DiscFloorRequest() {
  OmplReedsSheppRequest r;
  r.start = {0.1, 0.5, 0.0};
  r.goal = {0.9, 0.5, 0.0};
  r.turning_radius_m = 0.05;
  r.bounds = {0, 0, 1, 1};
  r.resolution_m = 0.02;
  r.max_iterations = 5000;
  r.tries = {{101, 103}, {201, 203}};
  r.is_free = [](double x, double y) { return std::hypot(x - 0.5, y - 0.5) > 0.2; };
  return r;
}

TEST(OmplPlugin, ReedsSheppPlanAvoidsTheDiscAndRepeatsItself) {
  const OmplReedsSheppRequest request = DiscFloorRequest();
  const OmplReedsSheppResult a = Plugin<OmplApi>().plan_reeds_shepp(request);
  ASSERT_TRUE(a.ends_valid);
  ASSERT_TRUE(a.solved) << a.message << a.error;
  ASSERT_GE(a.states.size(), 3u);
  EXPECT_GT(a.length_m, 0.8);
  ASSERT_GE(a.points.size(), 2u);
  for (const OmplSe2Pose& p : a.points) EXPECT_TRUE(request.is_free(p.x_m, p.y_m));
  EXPECT_NEAR(a.points.back().x_m, 0.9, 1e-9);
  const OmplReedsSheppResult b = Plugin<OmplApi>().plan_reeds_shepp(request);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t k = 0; k < a.points.size(); ++k) {
    EXPECT_EQ(a.points[k].x_m, b.points[k].x_m);
    EXPECT_EQ(a.points[k].y_m, b.points[k].y_m);
    EXPECT_EQ(a.points[k].yaw_rad, b.points[k].yaw_rad);
  }
  EXPECT_EQ(a.length_m, b.length_m);
}

TEST(OmplPlugin, ReedsSheppEndsOnlyWithoutTriesAndDirectWhenFree) {
  OmplReedsSheppRequest request = DiscFloorRequest();
  request.tries.clear();
  const OmplReedsSheppResult ends = Plugin<OmplApi>().plan_reeds_shepp(request);
  EXPECT_TRUE(ends.ends_valid);
  EXPECT_FALSE(ends.solved);
  request.start = {0.5, 0.5, 0.0};  // inside the disc
  EXPECT_FALSE(Plugin<OmplApi>().plan_reeds_shepp(request).ends_valid);
  OmplReedsSheppRequest open = DiscFloorRequest();
  open.is_free = [](double, double) { return true; };
  const OmplReedsSheppResult direct = Plugin<OmplApi>().plan_reeds_shepp(open);
  ASSERT_TRUE(direct.solved);
  EXPECT_EQ(direct.states.size(), 2u);  // the direct motion, no planning
  EXPECT_NEAR(direct.length_m, 0.8, 1e-9);
}

}  // namespace
}  // namespace pbdvr::robot
