#pragma once
// Inverse kinematics along a whole Cartesian trajectory with continuity: each waypoint starts
// from the previous waypoint's solution (random restarts only when that fails), and a joint
// that moves more than max_joint_step_rad between neighbours is flagged as a joint flip; with
// times, joint speeds above the model's limits are flagged too. Joint limits hold at every
// waypoint (SolveIk never leaves them).

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/robot/arm/kinematics.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::robot {

struct IkTrajectoryOptions {
  IkOptions ik;
  double max_joint_step_rad = 0.5;  // a larger move of one joint between neighbours is a flip
  bool position_only = false;       // ignore the waypoints' orientations
  std::string Check() const;
  void Describe(OptionRegistry& r, std::string_view section);
};

struct IkTrajectoryResult {
  std::vector<Eigen::VectorXd> q;   // one per waypoint (the best found when unreachable)
  std::vector<bool> converged;      // per waypoint
  std::vector<size_t> unreachable;  // waypoint indices
  std::vector<size_t> flips;        // waypoint k: a joint jumped between k-1 and k
  std::vector<size_t> too_fast;     // waypoint k: a joint exceeded its speed from k-1
  double max_joint_step_rad = 0.0;  // largest single-joint move between neighbours
  double max_position_error_m = 0.0;
  bool ok() const { return unreachable.empty() && flips.empty() && too_fast.empty(); }
  std::string summary;  // one line
};

// base_from_tool targets, solved in order starting from `seed`. t_s (seconds, same length and
// strictly increasing) enables the speed check; pass {} to skip it. Throws pbdvr::Error for
// bad options, mismatched or non-finite input, or unsorted times.
IkTrajectoryResult SolveIkTrajectory(const RobotModel& model,
                                     const std::vector<Eigen::Isometry3d>& targets,
                                     const Eigen::VectorXd& seed,
                                     const IkTrajectoryOptions& options,
                                     const std::vector<double>& t_s = {});

}  // namespace pbdvr::robot
