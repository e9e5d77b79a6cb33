#pragma once
// Mobile manipulation planning (thesis 3.2, Algorithm 2): the base follows a NURBS through the
// user's via points, sampled at equal arc length and travelled at constant speed with the
// heading along the tangent, to a final pose computed from the region of interest near the
// object (the table edge nearest the last via point, facing the object, as close as the
// footprint allows and where the Manus reaches the object by IK). Sections of the interpolated
// path that collide with the map are replanned with OMPL (Reeds-Shepp, RRT-Connect). The
// arm folds out, reaches, grasps, folds in; the release phase repeats this towards a table. One
// verdict per step of Algorithm 2. Output format: datasets/README.md "Mobile plans".

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/core/json.h"
#include "pbdvr/nurbs/curve.h"
#include "pbdvr/robot/arm/kinematics.h"
#include "pbdvr/robot/mobile/floor_map.h"
#include "pbdvr/robot/mobile/mobile_base.h"
#include "pbdvr/robot/mobile/mobile_replan.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::robot {

struct MobilePlanOptions {
  double speed_m_s = 0.25;           // constant base speed along the path (<= base maximum)
  double turn_rate_rad_s = 0.75;     // largest turn rate; turns on the spot run at it (<= maximum)
  double sample_spacing_m = 0.05;    // arc length between consecutive base poses
  double clearance_margin_m = 0.05;  // the footprint disk grown by this must clear the map
  double max_standoff_m = 0.6;       // search the final pose up to this far beyond the closest
  double standoff_step_m = 0.02;     // step of that search
  double release_inset_m = 0.15;     // release point this far inside the table's edge
  // Replanning space: Reeds-Shepp (the synchronous drive may reverse; cusps become turns on the
  // spot). Not Dubins: Debian's OMPL 1.5 asserts (aborts) inside its Dubins distance on rare
  // state pairs, and RRT-Connect on the asymmetric Dubins space can loop in its connect step
  // without checking the time limit (seen on the test map with seed 2).
  ReplanStateSpace state_space = ReplanStateSpace::kReedsShepp;
  // Replanning planner. RRT-Connect only: it stops at its first solution, so with a locally
  // seeded sampler the result does not depend on time; RRT* needs a time or iteration budget.
  ReplanPlanner planner = ReplanPlanner::kRrtConnect;
  double turning_radius_m = 0.0;  // replanning turning radius; 0: 1.1 speed / turn rate
  double backoff_m = 0.6;  // a replanned section starts and ends this far from a collision (m)
  int max_planner_iterations = 20000;  // per RRT-Connect run (3 runs per attempt; no timer)
  int planner_attempts = 4;            // attempts per section (each backs off twice as far)
  int arm_steps = 20;                  // joint-space steps of each arm motion
  double grasp_tolerance_m = 0.005;    // the tool must end this close to the object / goal
  double grasp_height_m = 0.0;         // tool point above the object centre at the grasp
  uint64_t random_seed = 1;            // OMPL sampling
  IkOptions ik;                        // the Manus's inverse kinematics
  std::string Check() const;
  void Describe(OptionRegistry& r, std::string_view section);
};

struct MobilePlanInput {
  FloorMap map;
  MobileBaseModel base;
  RobotModel arm;
  std::vector<Eigen::Vector2d> approach_via;  // first point: the base's start position
  std::string object;                         // on one of the map's tables
  std::vector<Eigen::Vector2d> release_via;   // empty: no release phase
  std::string release_table;                  // table to put the object on
  std::string approach_via_source = "approach via points";  // names in error messages
  std::string release_via_source = "release via points";
};

struct TimedBasePose {
  double t_s = 0.0;
  BasePose pose;
};

struct ReplannedSection {
  double from_m = 0.0, to_m = 0.0;  // arc length of the interpolated path it replaces
  int planner_states = 0;
  double length_m = 0.0;
};

struct NavigationPlan {
  std::string name;                  // approach | release
  std::vector<Eigen::Vector2d> via;  // the user's via points, then the final position
  nurbs::Curve curve;                // interpolating `via` (z = 0)
  std::vector<ReplannedSection> replanned;
  std::vector<TimedBasePose> poses;  // equal spacing, constant speed, then turns on spot
  double path_length_m = 0.0;
  double duration_s = 0.0;
  double min_clearance_m = 0.0;      // of the footprint centre (min over poses and midpoints)
  double max_turn_rate_rad_s = 0.0;  // largest heading rate while driving (finite differences)
  int stops = 0;  // turns on the spot inside the path (bends sharper than the turn rate)
  bool collision_free = false;
  std::string message;
};

struct ArmStep {
  int step = 0;  // Algorithm 2 step number
  std::string name;
  std::vector<Eigen::VectorXd> q;  // postures, equally spaced in time
  double t_start_s = 0.0, duration_s = 0.0;
  BasePose base_pose;                                    // the base stands still during arm motions
  Eigen::Vector3d tool_end_m = Eigen::Vector3d::Zero();  // world, FK at the last posture
  bool ok = false;
  std::string detail;
};

struct MobileStepVerdict {
  int step = 0;
  std::string name;
  std::string verdict;  // pass | fail | skipped
  std::string detail;
};

struct MobilePlanResult {
  bool passed = false;
  int failed_step = 0;  // first failing step, 0 if none
  NavigationPlan approach, release;
  bool has_release = false;
  BasePose grasp_base_pose, release_base_pose;
  Eigen::Vector3d object_m = Eigen::Vector3d::Zero(), release_point_m = Eigen::Vector3d::Zero();
  std::vector<ArmStep> arm_steps;
  std::vector<MobileStepVerdict> steps;  // the 12 steps of Algorithm 2
  std::string summary;                   // one line
};

// Algorithm 2 of the thesis as names, steps 1..12.
const std::vector<std::string>& Algorithm2StepNames();

// Throws pbdvr::Error for bad input (too few via points, a via point in a wall or table, an
// unknown object or table, an arm that is not the base's). Planning failures are verdicts.
MobilePlanResult PlanMobileManipulation(const MobilePlanOptions& options,
                                        const MobilePlanInput& input);
// Empty when the options' speed and turn rate are within the base's maxima, else the one-line
// problem (PlanMobileManipulation throws it; the CLI reports it as a usage error of its flags).
std::string CheckSpeedsForBase(const MobilePlanOptions& options, const MobileBaseModel& base);

// --- pieces, exposed for tests and the report ---

// Final base pose for working at `target` (world xy) on `table`: on the outward normal of the
// table edge nearest `last_via`, at the footprint's clearance plus `standoff_m`, facing target.
BasePose BasePoseAtTableEdge(const MapTable& table, const Eigen::Vector2d& target,
                             const Eigen::Vector2d& last_via, double clearance_m,
                             double standoff_m);

// Navigation from the via points (first = start) to `final_pose`: NURBS interpolation, equal
// arc-length samples, OMPL replanning of colliding sections, constant speed, a turn on the spot
// at the end to the final heading (and at the start from `start_yaw_rad` when given).
NavigationPlan PlanNavigation(const MobilePlanOptions& options, const FloorMap& map,
                              const MobileBaseModel& base, const std::vector<Eigen::Vector2d>& via,
                              const BasePose& final_pose, const double* start_yaw_rad, double t0_s,
                              const std::string& name);

// Points at equal arc length `spacing_m` (adjusted so that every gap is equal) along a
// polyline, both ends included.
std::vector<Eigen::Vector2d> ResamplePolyline(const std::vector<Eigen::Vector2d>& polyline,
                                              double spacing_m);

// Via points CSV: header x,y (metres, world frame), at least two rows; errors name file/row.
std::vector<Eigen::Vector2d> ReadViaCsv(const std::string& path);

Json MobilePlanToJson(const MobilePlanResult& result, const MobilePlanInput& input,
                      const MobilePlanOptions& options);

}  // namespace pbdvr::robot
