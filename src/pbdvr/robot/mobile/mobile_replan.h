#pragma once
// Non-holonomic replanning of one colliding section of a base path with OMPL: a Reeds-Shepp
// state space and RRT-Connect. OMPL runs in the plugin libpbdvr_ompl.so (common/
// ompl_plugin_api.h), loaded on the first replanning. (Why not Dubins: see
// MobilePlanOptions::state_space.)
//
// Determinism: every plan gets its own state sampler whose RNG is seeded locally from
// `random_seed`, the planner is internal::SolveRrtConnect (common/ompl_rrt.h: seeded, linear
// nearest neighbours, bounded by iterations, never by a timer) and the path is shortened by a
// deterministic shortcut instead of OMPL's random simplifier. When the direct motion is free it
// is taken without planning.
// Same request, same path, whatever was planned before in the process.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/robot/mobile/mobile_base.h"

namespace pbdvr::robot {

// One enumerator each for now: the choices name what is planned with (MobilePlanOptions says
// why not Dubins or RRT*).
enum class ReplanStateSpace { kReedsShepp };
inline constexpr EnumName<ReplanStateSpace> kReplanStateSpaceNames[] = {
    {ReplanStateSpace::kReedsShepp, "reedsshepp"}};
inline std::string_view ToString(ReplanStateSpace s) { return NameOf(s, kReplanStateSpaceNames); }

enum class ReplanPlanner { kRrtConnect };
inline constexpr EnumName<ReplanPlanner> kReplanPlannerNames[] = {
    {ReplanPlanner::kRrtConnect, "rrtconnect"}};
inline std::string_view ToString(ReplanPlanner p) { return NameOf(p, kReplanPlannerNames); }

struct ReplanRequest {
  BasePose start, goal;
  double turning_radius_m = 0.3;
  ReplanStateSpace state_space = ReplanStateSpace::kReedsShepp;
  ReplanPlanner planner = ReplanPlanner::kRrtConnect;
  int max_planner_iterations = 20000;  // per try; RRT-Connect normally ends much sooner
  int tries = 3;  // RRT-Connect runs (own seeds); the shortest shortcut path wins
  uint64_t random_seed = 1;
  Eigen::Vector4d bounds = Eigen::Vector4d(0, 0, 1, 1);  // min x, min y, max x, max y
  double resolution_m = 0.02;  // collision checking and output point spacing along motions
  std::function<bool(double x_m, double y_m)> is_free;
};

struct ReplanResult {
  bool solved = false;
  std::vector<BasePose> states;         // planner states after the forward shortcut
  std::vector<Eigen::Vector2d> points;  // the path densely sampled (about resolution_m apart)
  std::vector<double> yaw_rad;          // heading at each point
  double length_m = 0.0;
  std::string message;
};

ReplanResult ReplanSection(const ReplanRequest& request);

}  // namespace pbdvr::robot
