#pragma once
// Forward kinematics, link frames and the geometric Jacobian of a serial arm (general joints,
// model.h); inverse kinematics by damped least squares within joint limits (with restarts), for
// a full pose or a position, using a redundant arm's null space to stay near mid-range.

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/robot/arm/model.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::robot {

// base_from_tool at joint vector q.
Eigen::Isometry3d ForwardKinematics(const RobotModel& model, const Eigen::VectorXd& q);
// base_from_link_i for i = 0..dof (link 0 is the fixed base link), then the tool frame.
std::vector<Eigen::Isometry3d> LinkFrames(const RobotModel& model, const Eigen::VectorXd& q);
// 6 x dof geometric Jacobian of the tool frame in the base frame: rows vx vy vz wx wy wz.
Eigen::MatrixXd Jacobian(const RobotModel& model, const Eigen::VectorXd& q);

struct IkOptions {
  double position_tolerance_m = 1e-4;  // solved when the tool is this close
  double orientation_tolerance_rad = 1e-3;
  double orientation_weight_m = 0.2;  // metres per radian in the error norm
  double damping = 0.05;              // damped least squares lambda
  int max_iterations = 200;           // per start
  int restarts = 8;                   // random starts after the seed fails
  // Redundant tasks (7-DOF arm, or position only): each step adds gain x (preferred - q),
  // projected on the Jacobian's null space (I - J+ J); preferred = mid-range of the limits, with
  // the pull growing as 1 / (1 - d^2)^2 at normalised distance d from mid-range (steep at a limit).
  double null_space_gain = 0.1;
  bool null_space_towards_seed = false;         // prefer the seed posture instead
  double null_space_step_tolerance_rad = 1e-4;  // stop once that step is this small
  double null_space_max_motion_rad = 2.0;       // summed null-space steps per solve, at most
  uint64_t random_seed = 1;
  std::string Check() const;
  void Describe(OptionRegistry& r, std::string_view section);
};

struct IkResult {
  bool converged = false;
  Eigen::VectorXd q;
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  int iterations = 0;
};

// I - J+ J for a (rows x dof) Jacobian: joint motions that, to first order, leave the task
// unchanged.
Eigen::MatrixXd NullSpaceProjector(const Eigen::MatrixXd& jacobian);

// Solves for base_from_tool = target (orientation ignored when position_only), starting from
// `seed` (the previous waypoint's solution keeps a trajectory continuous). q stays within the
// joint limits at every iteration.
IkResult SolveIk(const RobotModel& model, const Eigen::Isometry3d& target,
                 const Eigen::VectorXd& seed, const IkOptions& options, bool position_only = false);

// The tool orientation used for position-only waypoints: tool z axis pointing down (-z world),
// tool x along world x.
Eigen::Quaterniond ToolDown();
// The tool at p pointing down (ToolDown), turned by yaw_rad about the world z axis: the one
// place simulation, program simulation, repair and mobile manipulation write this pose.
Eigen::Isometry3d ToolDownPose(const Eigen::Vector3d& p, double yaw_rad = 0.0);

}  // namespace pbdvr::robot
