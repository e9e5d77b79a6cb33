#pragma once
// Pregrasp planning by demonstration (thesis section 5.4.2): the hand's approach path before a
// grasp, fitted with the error-bounded NURBS (P&T 9.4.4, nurbs/fit.h), the hand orientation
// along it from the tracker, and the Barrett preshape at a fraction (90%) of the demonstrated
// flexion; written as a robot-ready trajectory (traj/trajectory_export.h) in Cartesian space
// (the arm's IK is the robot module's).

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/core/json.h"
#include "pbdvr/grasp/barrett.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/traj/trajectory_export.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::grasp {

struct PregraspOptions {
  int grasp = 1;    // which grasp event of the session (1 = first)
  int station = 1;  // tracker station on the hand
  // Start of the approach: this long before the grasp; 0 = from the previous release or
  // trial_start event (or the session start).
  double approach_s = 0.0;
  double min_step_m = 0.0005;      // drop tracker samples closer than this to the previous one
  double preshape_fraction = 0.9;  // preshape = this fraction of the grasp's flexions
  std::string barrett_file;   // Barrett mapping JSON (empty: built-in, datasets/grasp/barrett.json)
  std::string database_file;  // grasp database JSON: take the Barrett values from it
  std::string user;           // database user (empty: the session's subject)
  nurbs::ErrorBoundOptions fit;  // error-bounded NURBS of the approach path
  traj::TrajectoryExportOptions trajectory;
  PregraspOptions() { fit.tolerance_m = 0.005; }
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct PregraspPlan {
  enum class Status { kOk, kToleranceNotMet };
  Status status = Status::kOk;
  std::string message;
  std::string summary;
  std::string subject;
  std::string object;
  double grasp_t_s = 0.0;
  int label = 0;               // demonstrated grasp label (0 when the session does not say)
  int barrett_label = 0;       // grouped label the Barrett executes
  std::string barrett_source;  // "demonstration" or "database"
  int path_samples = 0;
  nurbs::FitResult fit;
  traj::RobotTrajectory trajectory;                 // in the world frame
  std::vector<Eigen::Quaterniond> orientations;     // world_from_hand at each waypoint
  std::array<double, kBarrettDofs> grasp_rad{};     // f3_thumb, f1, f2, spread
  std::array<double, kBarrettDofs> preshape_rad{};  // flexions x fraction, spread as is
  std::array<double, 3> preshape_distal_rad{};
};
// The status as a name in lower snake case (e.g. "tolerance_not_met"); empty for a value outside
// the enum.
std::string_view ToString(PregraspPlan::Status status);

PregraspPlan PlanPregrasp(const PregraspOptions& options, const std::string& session_path);
Json PregraspPlanToJson(const PregraspPlan& plan);
// CSV twin: t,x,y,z,vx,vy,vz,qw,qx,qy,qz per waypoint.
std::string PregraspPlanCsv(const PregraspPlan& plan);

}  // namespace pbdvr::grasp
