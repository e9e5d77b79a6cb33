#include "pbdvr/robot/mobile/mobile_replan.h"

#include <cmath>
#include <memory>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/robot/common/ompl_rrt.h"

namespace pbdvr::robot {
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace {

using Se2State = ob::SE2StateSpace::StateType;

// Uniform (x, y, yaw) in the map bounds from an RNG seeded for this plan only.
class SeededSe2Sampler : public ob::StateSampler {
 public:
  SeededSe2Sampler(const ob::StateSpace* space, const Eigen::Vector4d& bounds, uint64_t seed)
      : ob::StateSampler(space), bounds_(bounds) {
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(Rng(seed).NextU64() & 0x7fffffffu));
  }
  void sampleUniform(ob::State* state) override {
    auto* s = state->as<Se2State>();
    // y before x: the order GCC gave these unsequenced arguments, fixed for every compiler.
    const double y = rng_.uniformReal(bounds_[1], bounds_[3]);
    s->setXY(rng_.uniformReal(bounds_[0], bounds_[2]), y);
    s->setYaw(rng_.uniformReal(-M_PI, M_PI));
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const auto* n = near->as<Se2State>();
    auto* s = state->as<Se2State>();
    // y before x, as in sampleUniform.
    const double dy = rng_.uniformReal(-distance, distance);
    s->setXY(std::clamp(n->getX() + rng_.uniformReal(-distance, distance), bounds_[0], bounds_[2]),
             std::clamp(n->getY() + dy, bounds_[1], bounds_[3]));
    s->setYaw(std::remainder(n->getYaw() + rng_.uniformReal(-M_PI, M_PI), 2 * M_PI));
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double sd) override {
    const auto* m = mean->as<Se2State>();
    auto* s = state->as<Se2State>();
    const double dy = rng_.gaussian(0, sd);  // y before x, as in sampleUniform
    s->setXY(std::clamp(m->getX() + rng_.gaussian(0, sd), bounds_[0], bounds_[2]),
             std::clamp(m->getY() + dy, bounds_[1], bounds_[3]));
    s->setYaw(std::remainder(m->getYaw() + rng_.gaussian(0, sd), 2 * M_PI));
  }

 private:
  Eigen::Vector4d bounds_;
};

BasePose ToPose(const ob::State* state) {
  const auto* s = state->as<Se2State>();
  return {s->getX(), s->getY(), s->getYaw()};
}

// The SE(2) space of the request (bounds, checker, resolution) whose samplers are seeded from
// *seed when the planner allocates them.
ob::SpaceInformationPtr MakeSe2Space(const ReplanRequest& request,
                                     const std::shared_ptr<uint64_t>& seed) {
  ob::StateSpacePtr space;
  if (request.state_space == ReplanStateSpace::kReedsShepp) {
    space = std::make_shared<ob::ReedsSheppStateSpace>(request.turning_radius_m);
  } else {
    Fail("unknown state space {} (reedsshepp)", static_cast<int>(request.state_space));
  }
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, request.bounds[0]);
  bounds.setLow(1, request.bounds[1]);
  bounds.setHigh(0, request.bounds[2]);
  bounds.setHigh(1, request.bounds[3]);
  space->as<ob::SE2StateSpace>()->setBounds(bounds);
  const Eigen::Vector4d b = request.bounds;
  space->setStateSamplerAllocator([b, seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSe2Sampler>(s, b, *seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const auto is_free = request.is_free;
  si->setStateValidityChecker([is_free, si_raw = si.get()](const ob::State* state) {
    const auto* s = state->as<Se2State>();
    return si_raw->satisfiesBounds(state) && is_free(s->getX(), s->getY());
  });
  si->setStateValidityCheckingResolution(request.resolution_m / space->getMaximumExtent());
  si->setup();
  return si;
}

// Shortcut: from each kept state jump to the farthest later state reachable by one checked
// motion (deterministic, unlike OMPL's randomised simplifier). Empty if a step is invalid.
std::vector<ob::State*> ShortcutStates(const ob::SpaceInformationPtr& si,
                                       const std::vector<ob::State*>& states) {
  // Greedy forward extension first (linear in the path length), then, on the few states
  // left, the farthest reachable state from each.
  std::vector<ob::State*> greedy = {states.front()};
  size_t i = 0;
  while (i + 1 < states.size()) {
    size_t j = i + 1;
    if (!si->checkMotion(states[i], states[j])) return std::vector<ob::State*>{};
    while (j + 1 < states.size() && si->checkMotion(states[i], states[j + 1])) ++j;
    greedy.push_back(states[j]);
    i = j;
  }
  std::vector<ob::State*> kept = {greedy.front()};
  i = 0;
  while (i + 1 < greedy.size()) {
    size_t j = greedy.size() - 1;
    while (j > i + 1 && !si->checkMotion(greedy[i], greedy[j])) --j;
    kept.push_back(greedy[j]);
    i = j;
  }
  return kept;
}

double StatesLength(const ob::SpaceInformationPtr& si, const std::vector<ob::State*>& states) {
  double l = 0;
  for (size_t k = 0; k + 1 < states.size(); ++k) l += si->distance(states[k], states[k + 1]);
  return l;
}

// The direct motion first; otherwise the shortest of `tries` RRT-Connect runs, each with its
// own locally seeded sampler. Empty (and result->message why) when none found a path;
// *keep_alive owns the states of the path returned.
std::vector<ob::State*> ShortestOfTries(
    const ReplanRequest& request, const ob::SpaceInformationPtr& si, uint64_t* seed,
    ob::ScopedState<ob::SE2StateSpace>& start, ob::ScopedState<ob::SE2StateSpace>& goal,
    std::vector<std::shared_ptr<ob::ProblemDefinition>>* keep_alive, ReplanResult* result) {
  std::vector<ob::State*> kept;
  const bool direct = si->checkMotion(start.get(), goal.get());
  if (direct) kept = {start.get(), goal.get()};
  for (int attempt = 0; !direct && attempt < request.tries; ++attempt) {
    *seed = Rng::Derive(request.random_seed, static_cast<uint64_t>(attempt)).NextU64();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, goal, 1e-6);
    const auto planner_seed = static_cast<std::uint_fast32_t>(*seed ^ (*seed >> 32)) | 1u;
    const ob::PlannerStatus status =
        internal::SolveRrtConnect(si, pdef, planner_seed, request.max_planner_iterations);
    if (status != ob::PlannerStatus::EXACT_SOLUTION || pdef->hasApproximateSolution()) {
      result->message = "no path found (" + status.asString() + ")";
      continue;
    }
    std::vector<ob::State*> states = pdef->getSolutionPath()->as<og::PathGeometric>()->getStates();
    if (si->distance(states.back(), goal.get()) > 1e-9) states.push_back(goal.get());
    std::vector<ob::State*> candidate = ShortcutStates(si, states);
    if (candidate.empty()) {
      result->message = "planner path has an invalid motion";
      continue;
    }
    keep_alive->push_back(pdef);  // owns the states of `candidate`
    if (kept.empty() || StatesLength(si, candidate) < StatesLength(si, kept)) kept = candidate;
  }
  return kept;
}

// The kept states, their length and the path through them sampled every resolution_m.
void FillSolvedPath(const ob::SpaceInformationPtr& si, const std::vector<ob::State*>& kept,
                    double resolution_m, ReplanResult* result) {
  for (const ob::State* s : kept) result->states.push_back(ToPose(s));
  ob::State* tmp = si->allocState();
  for (size_t k = 0; k + 1 < kept.size(); ++k) {
    const double d = si->distance(kept[k], kept[k + 1]);
    result->length_m += d;
    const int n = std::max(1, static_cast<int>(std::ceil(d / resolution_m)));
    for (int m = 0; m < n; ++m) {
      si->getStateSpace()->interpolate(kept[k], kept[k + 1], static_cast<double>(m) / n, tmp);
      const BasePose p = ToPose(tmp);
      result->points.emplace_back(p.x_m, p.y_m);
      result->yaw_rad.push_back(p.yaw_rad);
    }
  }
  const BasePose last = ToPose(kept.back());
  result->points.emplace_back(last.x_m, last.y_m);
  result->yaw_rad.push_back(last.yaw_rad);
  si->freeState(tmp);
  result->solved = true;
}

}  // namespace

ReplanResult ReplanSection(const ReplanRequest& request) {
  if (!request.is_free) Fail("replanning needs a validity checker");
  if (!(request.turning_radius_m > 0)) Fail("turning radius must be positive");
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // stderr carries pbdvr's one-line errors only
  // Each try's sampler is seeded from *seed when the planner allocates it.
  auto seed = std::make_shared<uint64_t>(request.random_seed);
  const ob::SpaceInformationPtr si = MakeSe2Space(request, seed);
  const ob::StateSpacePtr& space = si->getStateSpace();
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(request.start.x_m, request.start.y_m);
  start->setYaw(request.start.yaw_rad);
  goal->setXY(request.goal.x_m, request.goal.y_m);
  goal->setYaw(request.goal.yaw_rad);
  ReplanResult result;
  if (!si->isValid(start.get()) || !si->isValid(goal.get())) {
    result.message = "start or goal of the section is not collision-free";
    return result;
  }
  if (request.planner != ReplanPlanner::kRrtConnect) {
    Fail("unknown planner {} (rrtconnect)", static_cast<int>(request.planner));
  }
  if (request.tries < 1) Fail("replanning needs at least one try");
  std::vector<std::shared_ptr<ob::ProblemDefinition>> keep_alive;
  const std::vector<ob::State*> kept =
      ShortestOfTries(request, si, seed.get(), start, goal, &keep_alive, &result);
  if (kept.empty()) return result;
  FillSolvedPath(si, kept, request.resolution_m, &result);
  return result;
}

}  // namespace pbdvr::robot
