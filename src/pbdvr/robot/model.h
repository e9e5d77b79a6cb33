#pragma once
// Serial robot arms described by standard Denavit-Hartenberg tables (datasets/robots/*.json,
// format in datasets/README.md "Robot models"): joint i transforms link i-1 into link i by
// Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), with theta_i = q_i + offset_i for a revolute joint
// and d_i = q_i + offset_i for a prismatic one. world_from_base places the arm; flange_from_tool
// is the tool (gripper) frame on the last link.

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace pbdvr::robot {

struct Joint {
  std::string name;
  bool prismatic = false;
  double a_m = 0.0, alpha_rad = 0.0, d_m = 0.0, offset = 0.0;  // DH parameters
  double lower = -3.14159, upper = 3.14159;                    // limits (rad or m)
  double max_velocity = 1.0;                                   // rad/s or m/s
  double link_radius_m = 0.04;  // capsule radius of the link this joint moves (collisions)
};

struct RobotModel {
  std::string name;
  std::string source;  // file it came from
  std::vector<Joint> joints;
  Eigen::Isometry3d base_from_link0 = Eigen::Isometry3d::Identity();  // fixed base offset
  Eigen::Isometry3d flange_from_tool = Eigen::Isometry3d::Identity();
  int dof() const { return static_cast<int>(joints.size()); }
  Eigen::VectorXd Lower() const;
  Eigen::VectorXd Upper() const;
  Eigen::VectorXd MaxVelocity() const;
  // A joint vector in the middle of the limits (the IK's default start).
  Eigen::VectorXd Home() const;
};

// "puma560", "manus", "spider" (datasets/robots/<name>.json) or a path to a model file. Throws
// pbdvr::Error naming the file and the field for a malformed model, listing the known names
// for an unknown one.
RobotModel LoadRobotModel(const std::string& name_or_path);
std::vector<std::string> KnownRobots();

}  // namespace pbdvr::robot
