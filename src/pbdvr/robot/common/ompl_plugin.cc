// libpbdvr_ompl.so (pbdvr/robot/common/ompl_plugin_api.h): the OMPL plans of repair.cc's Plan
// and mobile_replan.cc's ReplanSection, with common/ompl_rrt.h's seeded RRT-Connect.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>

#include "pbdvr/core/plugin.h"
#include "pbdvr/robot/common/ompl_plugin_api.h"
#include "pbdvr/robot/common/ompl_rrt.h"

namespace pbdvr::robot {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// ---- repair.cc's Plan: a box of R^3 ----

// OMPL's uniform sampler with its own seeded generator (one per plan: deterministic).
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// OMPL's path simplifier (random partial shortcuts) with its own seeded generator.
class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

void PlanBoxInto(const OmplBoxPlanRequest& request, OmplBoxPlanResult* result) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (unsigned i = 0; i < 3; ++i) {
    bounds.setLow(i, request.lo[i]);
    bounds.setHigh(i, request.hi[i]);
  }
  space->setBounds(bounds);
  const std::uint_fast32_t sampler_seed = request.sampler_seed;
  space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, sampler_seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const auto& is_valid = request.is_valid;
  si->setStateValidityChecker([&is_valid](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return is_valid({v->values[0], v->values[1], v->values[2]});
  });
  si->setStateValidityCheckingResolution(request.check_step_m / space->getMaximumExtent());
  si->setup();
  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  for (unsigned i = 0; i < 3; ++i) {
    start[i] = request.start[i];
    goal[i] = request.goal[i];
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal, 1e-9);
  const ob::PlannerStatus status =
      internal::SolveRrtConnect(si, pdef, request.planner_seed, request.max_iterations);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return;
  og::PathGeometric& solution = *pdef->getSolutionPath()->as<og::PathGeometric>();
  // Partial shortcuts between random points of the path (a fixed number of attempts).
  SeededSimplifier simplifier(si, request.simplifier_seed);
  simplifier.shortcutPath(solution, 200, 50);
  simplifier.reduceVertices(solution, 200, 50);
  for (const ob::State* s : solution.getStates()) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    result->path.push_back({v->values[0], v->values[1], v->values[2]});
  }
  result->solved = true;
}

// ---- mobile_replan.cc's ReplanSection: Reeds-Shepp SE(2) ----

using Se2State = ob::SE2StateSpace::StateType;

// Uniform (x, y, yaw) in the map bounds from an RNG seeded for this plan only.
class SeededSe2Sampler : public ob::StateSampler {
 public:
  SeededSe2Sampler(const ob::StateSpace* space, const std::array<double, 4>& bounds,
                   std::uint_fast32_t seed)
      : ob::StateSampler(space), bounds_(bounds) {
    rng_.setLocalSeed(seed);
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
  std::array<double, 4> bounds_;
};

OmplSe2Pose PoseOf(const ob::State* state) {
  const auto* s = state->as<Se2State>();
  return {s->getX(), s->getY(), s->getYaw()};
}

// The SE(2) space of the request (bounds, checker, resolution) whose samplers are seeded from
// *seed when the planner allocates them.
ob::SpaceInformationPtr MakeSe2Space(const OmplReedsSheppRequest& request,
                                     const std::shared_ptr<std::uint_fast32_t>& seed) {
  ob::StateSpacePtr space = std::make_shared<ob::ReedsSheppStateSpace>(request.turning_radius_m);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, request.bounds[0]);
  bounds.setLow(1, request.bounds[1]);
  bounds.setHigh(0, request.bounds[2]);
  bounds.setHigh(1, request.bounds[3]);
  space->as<ob::SE2StateSpace>()->setBounds(bounds);
  const std::array<double, 4> b = request.bounds;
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

// The direct motion first; otherwise the shortest of the RRT-Connect tries, each with its own
// locally seeded sampler. Empty (and result->message why) when none found a path;
// *keep_alive owns the states of the path returned.
std::vector<ob::State*> ShortestOfTries(
    const OmplReedsSheppRequest& request, const ob::SpaceInformationPtr& si,
    std::uint_fast32_t* seed, ob::ScopedState<ob::SE2StateSpace>& start,
    ob::ScopedState<ob::SE2StateSpace>& goal,
    std::vector<std::shared_ptr<ob::ProblemDefinition>>* keep_alive, OmplReedsSheppResult* result) {
  std::vector<ob::State*> kept;
  const bool direct = si->checkMotion(start.get(), goal.get());
  if (direct) kept = {start.get(), goal.get()};
  for (size_t attempt = 0; !direct && attempt < request.tries.size(); ++attempt) {
    *seed = request.tries[attempt].sampler_seed;
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, goal, 1e-6);
    const ob::PlannerStatus status = internal::SolveRrtConnect(
        si, pdef, request.tries[attempt].planner_seed, request.max_iterations);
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
                    double resolution_m, OmplReedsSheppResult* result) {
  for (const ob::State* s : kept) result->states.push_back(PoseOf(s));
  ob::State* tmp = si->allocState();
  for (size_t k = 0; k + 1 < kept.size(); ++k) {
    const double d = si->distance(kept[k], kept[k + 1]);
    result->length_m += d;
    const int n = std::max(1, static_cast<int>(std::ceil(d / resolution_m)));
    for (int m = 0; m < n; ++m) {
      si->getStateSpace()->interpolate(kept[k], kept[k + 1], static_cast<double>(m) / n, tmp);
      result->points.push_back(PoseOf(tmp));
    }
  }
  result->points.push_back(PoseOf(kept.back()));
  si->freeState(tmp);
  result->solved = true;
}

void PlanReedsSheppInto(const OmplReedsSheppRequest& request, OmplReedsSheppResult* result) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // stderr carries pbdvr's one-line errors only
  // Each try's sampler is seeded from *seed when the planner allocates it.
  auto seed = std::make_shared<std::uint_fast32_t>(request.initial_sampler_seed);
  const ob::SpaceInformationPtr si = MakeSe2Space(request, seed);
  const ob::StateSpacePtr& space = si->getStateSpace();
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(request.start.x_m, request.start.y_m);
  start->setYaw(request.start.yaw_rad);
  goal->setXY(request.goal.x_m, request.goal.y_m);
  goal->setYaw(request.goal.yaw_rad);
  if (!si->isValid(start.get()) || !si->isValid(goal.get())) return;
  result->ends_valid = true;
  if (request.tries.empty()) return;
  std::vector<std::shared_ptr<ob::ProblemDefinition>> keep_alive;
  const std::vector<ob::State*> kept =
      ShortestOfTries(request, si, seed.get(), start, goal, &keep_alive, result);
  if (kept.empty()) return;
  FillSolvedPath(si, kept, request.resolution_m, result);
}

// An entry point of the table: plan_into's result, or an empty one with OMPL's message when it
// throws (OMPL's exceptions do not cross into pbdvr).
template <class Request, class Result, void (*plan_into)(const Request&, Result*)>
Result CatchingOmpl(const Request& request) {
  Result result;
  try {
    plan_into(request, &result);
  } catch (const ompl::Exception& e) {
    result = Result{};
    result.error = e.what();
  }
  return result;
}

const OmplApi kOmplApi{
    &CatchingOmpl<OmplBoxPlanRequest, OmplBoxPlanResult, &PlanBoxInto>,
    &CatchingOmpl<OmplReedsSheppRequest, OmplReedsSheppResult, &PlanReedsSheppInto>};

}  // namespace
}  // namespace pbdvr::robot

PBDVR_PLUGIN_ENTRY(ompl, pbdvr::robot::OmplApi, pbdvr::robot::kOmplApi)
