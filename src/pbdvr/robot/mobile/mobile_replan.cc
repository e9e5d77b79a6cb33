#include "pbdvr/robot/mobile/mobile_replan.h"

#include <cstdint>
#include <vector>

#include "pbdvr/core/error.h"
#include "pbdvr/core/plugin.h"
#include "pbdvr/core/random.h"
#include "pbdvr/robot/common/ompl_plugin_api.h"

namespace pbdvr::robot {
namespace {

// The local seed of the samplers planning from `seed` (the first draw of its own Rng).
std::uint_fast32_t SamplerSeed(uint64_t seed) {
  return static_cast<std::uint_fast32_t>(Rng(seed).NextU64() & 0x7fffffffu);
}

BasePose ToPose(const OmplSe2Pose& p) { return {p.x_m, p.y_m, p.yaw_rad}; }

OmplSe2Pose ToOmpl(const BasePose& p) { return {p.x_m, p.y_m, p.yaw_rad}; }

}  // namespace

ReplanResult ReplanSection(const ReplanRequest& request) {
  if (!request.is_free) Fail("replanning needs a validity checker");
  if (!(request.turning_radius_m > 0)) Fail("turning radius must be positive");
  if (request.state_space != ReplanStateSpace::kReedsShepp) {
    Fail("unknown state space {} (reedsshepp)", static_cast<int>(request.state_space));
  }
  OmplReedsSheppRequest plan;
  plan.start = ToOmpl(request.start);
  plan.goal = ToOmpl(request.goal);
  plan.turning_radius_m = request.turning_radius_m;
  plan.bounds = {request.bounds[0], request.bounds[1], request.bounds[2], request.bounds[3]};
  plan.resolution_m = request.resolution_m;
  plan.max_iterations = request.max_planner_iterations;
  plan.initial_sampler_seed = SamplerSeed(request.random_seed);
  plan.is_free = request.is_free;
  // A bad planner or try count fails once the ends are known to be valid (the plugin checks
  // only them when given no tries).
  const bool plannable = request.planner == ReplanPlanner::kRrtConnect && request.tries >= 1;
  for (int attempt = 0; plannable && attempt < request.tries; ++attempt) {
    // Each try's sampler seed and planner seed come from its own derived seed.
    const uint64_t seed = Rng::DeriveU64(request.random_seed, static_cast<uint64_t>(attempt));
    OmplReedsSheppTry t;
    t.sampler_seed = SamplerSeed(seed);
    t.planner_seed = static_cast<std::uint_fast32_t>(seed ^ (seed >> 32)) | 1u;
    plan.tries.push_back(t);
  }
  const OmplReedsSheppResult planned = Plugin<OmplApi>().plan_reeds_shepp(plan);
  if (!planned.error.empty()) Fail("replanning (OMPL): {}", planned.error);
  ReplanResult result;
  if (!planned.ends_valid) {
    result.message = "start or goal of the section is not collision-free";
    return result;
  }
  if (request.planner != ReplanPlanner::kRrtConnect) {
    Fail("unknown planner {} (rrtconnect)", static_cast<int>(request.planner));
  }
  if (request.tries < 1) Fail("replanning needs at least one try");
  result.message = planned.message;
  if (!planned.solved) return result;
  result.solved = true;
  for (const OmplSe2Pose& s : planned.states) result.states.push_back(ToPose(s));
  for (const OmplSe2Pose& p : planned.points) {
    result.points.emplace_back(p.x_m, p.y_m);
    result.yaw_rad.push_back(p.yaw_rad);
  }
  result.length_m = planned.length_m;
  return result;
}

}  // namespace pbdvr::robot
