#pragma once
// Serial robot arms (and an optional gripper on the flange). A joint is a general
//   parent_from_child(q) = parent_from_origin * Motion(axis, q + offset) * origin_from_child
// (rotation about, or translation along, a unit axis of the joint's origin frame), onto which
// both formats map:
// - Denavit-Hartenberg tables (datasets/robots/*.json, datasets/README.md "Robot models"):
//   Rz(theta) Tz(d) Tx(a) Rx(alpha) is Motion(z, q + offset) * Tz(d) Tx(a) Rx(alpha) for a
//   revolute joint (theta = q + offset) and Motion(z, q + offset) * Rz(theta) Tz(d) Tx(a)
//   Rx(alpha) for a prismatic one (d = q + offset + d, theta fixed), since Rz and Tz commute;
// - URDF (urdf.h): parent_from_origin is the joint's <origin>, origin_from_child identity.
// world_from_base places the arm elsewhere; flange_from_tool is the tool frame on the last link
// (the gripper's TCP when a gripper is mounted).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/robot/gripper/gripper.h"

namespace pbdvr::robot {

struct Joint {
  std::string name;
  bool prismatic = false;
  Eigen::Isometry3d parent_from_origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the origin frame
  Eigen::Isometry3d origin_from_child = Eigen::Isometry3d::Identity();
  double offset = 0.0;                       // added to q (rad or m)
  double lower = -3.14159, upper = 3.14159;  // limits (rad or m)
  double max_velocity = 1.0;                 // rad/s or m/s
  double max_acceleration = 0.0;             // rad/s^2 or m/s^2; 0 when the model file gives none
  double link_radius_m = 0.04;  // capsule radius of the link this joint moves (collisions)
  // parent_from_child at joint value q.
  Eigen::Isometry3d Transform(double q) const;
};

// A standard DH joint (Rz(theta) Tz(d) Tx(a) Rx(alpha)); theta_rad is the fixed joint angle of
// a prismatic joint and is ignored for a revolute one (its angle is q + offset).
Joint DhJoint(std::string name, bool prismatic, double a_m, double alpha_rad, double d_m,
              double theta_rad = 0.0);

struct RobotModel {
  std::string name;
  std::string source;  // file it came from ("puma560+barrett" for a composition by name)
  std::vector<Joint> joints;
  Eigen::Isometry3d base_from_link0 = Eigen::Isometry3d::Identity();  // fixed base offset
  Eigen::Isometry3d flange_from_tool = Eigen::Isometry3d::Identity();
  // Mounted on the flange, in the flange (last link) frame; flange_from_tool is its TCP.
  std::optional<Gripper> gripper;
  int dof() const { return static_cast<int>(joints.size()); }
  Eigen::VectorXd Lower() const;
  Eigen::VectorXd Upper() const;
  Eigen::VectorXd MaxVelocity() const;
  // A joint vector in the middle of the limits (the IK's default start).
  Eigen::VectorXd Home() const;
};

// An arm: "puma560", "manus", "spider" (datasets/robots/<name>.json or .urdf) or a path to a
// DH .json or a .urdf file; an arm with a gripper: "ARM+GRIPPER" ("puma560+barrett") or a
// composition file {"arm": ..., "gripper": ...}. Throws pbdvr::Error naming the file and the
// field for a malformed model, or CheckRobotName's text for an unknown name.
RobotModel LoadRobotModel(const std::string& name_or_path);
// Empty when LoadRobotModel finds a file for `name_or_path` (its arm and gripper for
// "ARM+GRIPPER"; the files may still be malformed), else the one-line message listing the
// known names. Whether an unknown name is a command-line mistake is the caller's to say.
std::string CheckRobotName(const std::string& name_or_path);
// Arm and composition names in datasets/robots (grippers: KnownGrippers()).
std::vector<std::string> KnownRobots();
// The arm with `gripper` mounted at flange_from_gripper: the gripper is re-expressed in the
// flange frame and flange_from_tool becomes its TCP.
RobotModel MountGripper(
    RobotModel arm, Gripper gripper,
    const Eigen::Isometry3d& flange_from_gripper = Eigen::Isometry3d::Identity());

}  // namespace pbdvr::robot
