#pragma once
// The one way robot/ plans with OMPL, compiled into libpbdvr_ompl.so only (common/
// ompl_plugin.cc; the rest of robot/ plans through common/ompl_plugin_api.h and never includes
// OMPL). RRT-Connect with its own locally seeded generator, a linear nearest-neighbour structure
// (GNAT draws random pivots from its own RNG) and a stop after a number of iterations, never a
// time limit: the same request gives the same path on an idle or a loaded machine, whatever was
// planned before in the process. OMPL's global seed can be set only once per process, so
// callers give each plan its own seeded state sampler too.

#include <cstdint>

#include <ompl/base/PlannerStatus.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>

namespace pbdvr::robot::internal {

// Solves `problem` (start and goal set) by RRT-Connect seeded with `seed`, checking the
// termination condition at most max_iterations times. The solution path, if any, is in
// `problem` (which owns its states).
ompl::base::PlannerStatus SolveRrtConnect(const ompl::base::SpaceInformationPtr& si,
                                          const ompl::base::ProblemDefinitionPtr& problem,
                                          std::uint_fast32_t seed, int max_iterations);

}  // namespace pbdvr::robot::internal
