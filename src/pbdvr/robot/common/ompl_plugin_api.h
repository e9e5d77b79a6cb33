#pragma once
// The OMPL plugin's interface (pbdvr/core/plugin.h): the seeded RRT-Connect plans of repair/
// (a box of R^3) and mobile/ (Reeds-Shepp SE(2)) in libpbdvr_ompl.so, so that only processes
// that plan load OMPL and its libraries (ODE, Boost serialization and filesystem, libccd).
//
// Determinism (common/ompl_rrt.h): every sampler, planner and simplifier gets its own local
// seed, given here; the caller derives them (pbdvr::Rng) and checks the request.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pbdvr::robot {

// repair.cc's Plan: RRT-Connect from start to goal in the box [lo, hi], then OMPL's
// PathSimplifier (shortcutPath and reduceVertices, 200 tries, 50 consecutive failures).
struct OmplBoxPlanRequest {
  std::array<double, 3> lo{}, hi{};
  std::array<double, 3> start{}, goal{};
  double check_step_m = 0.01;  // validity checking resolution along motions (m)
  int max_iterations = 1;      // RRT-Connect termination checks
  std::uint_fast32_t sampler_seed = 1, planner_seed = 1, simplifier_seed = 1;
  std::function<bool(const std::array<double, 3>& p)> is_valid;
};

struct OmplBoxPlanResult {
  bool solved = false;                      // an exact solution was found
  std::vector<std::array<double, 3>> path;  // its simplified states, start to goal
  std::string error;                        // OMPL threw (solved false)
};

// mobile_replan.cc's ReplanSection: the direct motion if free, else the shortest of the tries'
// RRT-Connect paths, each shortened by a deterministic shortcut; then sampled densely.
struct OmplSe2Pose {
  double x_m = 0, y_m = 0, yaw_rad = 0;
};

struct OmplReedsSheppTry {
  std::uint_fast32_t sampler_seed = 1;  // the local seed of the samplers of this try
  std::uint_fast32_t planner_seed = 1;
};

struct OmplReedsSheppRequest {
  OmplSe2Pose start, goal;
  double turning_radius_m = 0.3;
  std::array<double, 4> bounds{};  // min x, min y, max x, max y
  double resolution_m = 0.02;      // collision checking and output point spacing along motions
  int max_iterations = 1;          // per try
  // Seed of a sampler allocated before the first try (as planning always seeded one).
  std::uint_fast32_t initial_sampler_seed = 1;
  // Empty: only the ends are checked (the caller fails on a request without tries once it
  // knows they are valid, which is the order its checks always had).
  std::vector<OmplReedsSheppTry> tries;
  std::function<bool(double x_m, double y_m)> is_free;
};

struct OmplReedsSheppResult {
  bool ends_valid = false;  // start and goal within bounds and free
  bool solved = false;
  std::vector<OmplSe2Pose> states;  // planner states after the shortcut
  std::vector<OmplSe2Pose> points;  // the path sampled about resolution_m apart
  double length_m = 0.0;
  std::string message;  // why not solved (a try's planner status or an invalid motion)
  std::string error;    // OMPL threw
};

struct OmplApi {
  static constexpr const char* kName = "ompl";
  static constexpr int kAbi = 1;
  OmplBoxPlanResult (*plan_box)(const OmplBoxPlanRequest& request) = nullptr;
  OmplReedsSheppResult (*plan_reeds_shepp)(const OmplReedsSheppRequest& request) = nullptr;
};

}  // namespace pbdvr::robot
