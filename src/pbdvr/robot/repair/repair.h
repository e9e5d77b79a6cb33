#pragma once
// Collision repair of a learned trajectory (thesis 4.4, experiment 3, which the thesis fixed by
// hand with the NURBS editor, figure 4.11): where the tool point of a robot-ready trajectory
// collides, the colliding section is replanned and spliced into the curve.
//
// 1. Detection: the curve is sampled every check_step_m of arc length; a sample collides when
//    the tool sphere (tool_radius_m around the tool point: the carried object) comes closer
//    than clearance_m to a scene object other than the table (the object leaves from and
//    arrives on the table), or when the arm, followed by IK from sample to sample with the tool
//    pointing down, comes closer than simulate.collision_margin_m.
// 2. Each colliding run is widened by padding_m of arc length on both sides, and further until
//    both ends are valid for the planner; a run that reaches the curve's start or end cannot be
//    repaired (the trajectory starts or ends in collision).
// 3. Planning: OMPL RRT-Connect in a Cartesian R^3 space for the tool point (bounds: the
//    curve's bounding box grown by bounds_margin_m), a state being valid when the tool sphere
//    clears the scene by clearance_m + plan_margin_m and the arm reaches it by IK (seeded with
//    the section start's joints) without collision. Determinism: the state sampler and the
//    planner get their own RNG seeded by random_seed (RNG::setLocalSeed), nearest neighbours are
//    searched linearly, and the planner stops after max_planner_iterations iterations (never on
//    a clock); the path is simplified by OMPL's PathSimplifier (random partial shortcuts and
//    vertex reduction, a fixed number of attempts, its RNG seeded the same way), then by greedy
//    farthest-visible-vertex shortcuts over the densified path. Same input and seed give the
//    same path.
// 4. Refit: the shortcut path, resampled every resample_step_m, is interpolated by a NURBS of
//    the curve's degree with the original's tangent directions at both ends, mapped onto the
//    section's parameter interval and spliced between the untouched pieces of the original
//    (split by knot insertion): outside the sections the curve is the original, exactly.
//    When the refit cuts a corner into the scene, the section is replanned with twice the
//    plan margin (up to 3 times).
// 5. The repaired curve is re-timed by traj::ExportTrajectory with the original's speed,
//    acceleration, profile and sample period.

#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/core/json.h"
#include "pbdvr/nurbs/curve.h"
#include "pbdvr/robot/arm/model.h"
#include "pbdvr/robot/sim/simulate.h"
#include "pbdvr/traj/trajectory_export.h"

namespace pbdvr::scene {
struct Scene;
}

namespace pbdvr::robot {

struct RepairOptions {
  double tool_radius_m = 0.03;         // sphere around the tool point (the carried object)
  double clearance_m = 0.005;          // the sphere must stay this far from the scene
  double plan_margin_m = 0.02;         // extra clearance while planning (the refit rounds corners)
  double padding_m = 0.05;             // arc length added before and after a colliding run
  double check_step_m = 0.005;         // curve sampling for detection and edge checks
  double resample_step_m = 0.02;       // spacing of the points the new section interpolates
  double bounds_margin_m = 0.3;        // planning box: the curve's bounding box grown by this
  int max_planner_iterations = 20000;  // RRT-Connect iterations per plan (not a time limit)
  uint64_t random_seed = 1;
  std::string Check() const;
  void Describe(OptionRegistry& r, std::string_view section);
};

enum class RepairStatus { kUnchanged, kRepaired, kFailed };
// The status as a name in lower snake case (e.g. "failed"); empty for a value outside the enum.
std::string_view ToString(RepairStatus status);

struct RepairedSection {
  double u_start = 0.0, u_end = 0.0;  // parameter interval replaced (same in both curves)
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero(), end_m = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> path_m;  // planned path after shortcutting
  double length_before_m = 0.0, length_after_m = 0.0;
  double plan_margin_m = 0.0;  // margin of the plan that succeeded
  int attempts = 0;
};

struct RepairResult {
  RepairStatus status = RepairStatus::kUnchanged;
  std::string message;  // why it failed, when it did
  nurbs::Curve curve;   // the repaired curve (the original when unchanged or failed)
  std::vector<RepairedSection> sections;
  double min_clearance_before_m = 0.0;  // tool sphere to the scene (table excluded)
  double min_clearance_after_m = 0.0;
  traj::RobotTrajectory trajectory;  // re-timed (repaired or unchanged)
  std::string summary;               // one line
};

// Smallest distance of the tool sphere centred at `point` to the scene, the table excepted.
double ToolSphereClearance(const scene::Scene& scene, const Eigen::Vector3d& point,
                           double radius_m);

RepairResult RepairTrajectory(const RepairOptions& options, const SimulateOptions& simulate,
                              const RobotModel& model, const nurbs::Curve& curve,
                              const traj::TrajectoryExportOptions& timing,
                              const scene::Scene& scene);

// The curve and timing of a robot-ready trajectory JSON ("curve", "speed_m_s",
// "max_accel_m_s2", "profile", "frame"; the sample period from the first two waypoints).
// Throws naming the source and the key.
nurbs::Curve TrajectoryCurve(const Json& trajectory, const std::string& source);
traj::TrajectoryExportOptions TrajectoryTiming(const Json& trajectory, const std::string& source);

// The trajectory JSON of traj::TrajectoryToJson plus "repair": sections, clearances, seed.
Json RepairedTrajectoryJson(const RepairResult& result, const RepairOptions& options);

}  // namespace pbdvr::robot
