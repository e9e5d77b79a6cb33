#include "pbdvr/robot/common/ompl_rrt.h"

#include <memory>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

namespace pbdvr::robot::internal {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

class SeededRrtConnect : public og::RRTConnect {
 public:
  SeededRrtConnect(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

}  // namespace

ob::PlannerStatus SolveRrtConnect(const ob::SpaceInformationPtr& si,
                                  const ob::ProblemDefinitionPtr& problem, std::uint_fast32_t seed,
                                  int max_iterations) {
  auto planner = std::make_shared<SeededRrtConnect>(si, seed);
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();
  planner->setProblemDefinition(problem);
  planner->setup();
  int iterations = 0;
  const ob::PlannerTerminationCondition ptc(
      [&iterations, max_iterations] { return ++iterations > max_iterations; });
  return planner->solve(ptc);
}

}  // namespace pbdvr::robot::internal
