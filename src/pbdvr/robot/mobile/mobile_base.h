#pragma once
// A mobile base carrying an arm (thesis 3.2: the Nomad 200 with the Manus on its turret). The
// base moves in the floor plane (x, y, yaw; unicycle model of a synchronous drive) and its pose
// is the parent of the arm's: world_from_arm_base = world_from_base * base_from_arm, so the
// base's translation and rotation are carried to the arm and the tool. Model files:
// datasets/robots/<name>.json with "kind": "mobile_base" (format in datasets/README.md).

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/robot/arm/model.h"

namespace pbdvr::robot {

// Base pose in the floor plane: position (m, world frame) and heading (rad, from +x).
struct BasePose {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
};

struct MobileBaseModel {
  std::string name, source, drive;
  double radius_m = 0.25;            // body radius
  double height_m = 0.80;            // turret top above the floor
  double footprint_radius_m = 0.25;  // collision disk in the floor plane
  double max_speed_m_s = 0.5;
  double max_turn_rate_rad_s = 0.785;
  Eigen::Isometry3d base_from_arm = Eigen::Isometry3d::Identity();  // arm mount on the turret
  std::string arm_model;              // robot model name of the carried arm
  Eigen::VectorXd folded_q, ready_q;  // arm postures (rad): folded for travel, ready to work
};

// "nomad200" (datasets/robots/nomad200.json) or a path. Throws pbdvr::Error naming the file and
// field for a malformed model, or CheckMobileBaseName's text for an unknown name.
MobileBaseModel LoadMobileBase(const std::string& name_or_path);
// Empty when `name_or_path` is an existing file or a known base name, else the one-line
// "unknown mobile base" message (the CLI uses it to tell a mistyped --base from a bad file).
std::string CheckMobileBaseName(const std::string& name_or_path);

// world_from_base as a 3D pose (z up, base frame on the floor at the base centre).
Eigen::Isometry3d WorldFromBase(const BasePose& pose);
// The arm's base frame in the world: the base motion carried to the arm.
Eigen::Isometry3d WorldFromArmBase(const MobileBaseModel& base, const BasePose& pose);
// world_from_tool of the arm at q, carried by the base at `pose`.
Eigen::Isometry3d WorldFromTool(const MobileBaseModel& base, const RobotModel& arm,
                                const BasePose& pose, const Eigen::VectorXd& q);

// Unicycle motion: the pose after moving `dt_s` at forward speed v and turn rate omega (exact
// integration along the arc). A synchronous drive can turn on the spot (v = 0).
BasePose UnicycleStep(const BasePose& pose, double v_m_s, double omega_rad_s, double dt_s);

// Largest horizontal distance (m) of the arm's link capsules (link frames joined by segments,
// padded by each link's radius) from the base centre at posture q: the folded posture must stay
// within the footprint.
double ArmHorizontalExtent(const MobileBaseModel& base, const RobotModel& arm,
                           const Eigen::VectorXd& q);

// Joint-space interpolation from q_from to q_to in `steps` equal steps (steps + 1 postures,
// both ends included), for fold-out and fold-in.
struct JointMotion {
  std::vector<Eigen::VectorXd> q;
  bool within_limits = true;
  int first_violation = -1;  // posture index of the first limit violation, -1 if none
  double duration_s = 0.0;   // at the arm's joint speed limits (slowest joint sets the pace)
};
JointMotion InterpolateJoints(const RobotModel& arm, const Eigen::VectorXd& q_from,
                              const Eigen::VectorXd& q_to, int steps);

}  // namespace pbdvr::robot
