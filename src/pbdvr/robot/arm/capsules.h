#pragma once
// The collision geometry of a robot: one capsule per moving link (and, with a gripper, its
// palm and fingers carried by the flange), in the robot's base frame. simulate.cc checks these
// against the scene; the capsule list is the single place where a model's shape is described.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/robot/arm/model.h"

namespace pbdvr::robot {

struct Capsule {
  Eigen::Vector3d a_m = Eigen::Vector3d::Zero();  // segment ends, base frame
  Eigen::Vector3d b_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  std::string part;  // "link 2", "palm", "finger 1 link 2"
  // Links that stand on the robot's pedestal may touch the table it is bolted to.
  bool may_touch_support = false;
};

// The capsules of `model` at joint vector q (zero-length or zero-radius links are left out):
// link i runs from joint i's origin to joint i+1's (the last one to the flange). A mounted
// gripper is open (closure 0) at its default spread.
std::vector<Capsule> RobotCapsules(const RobotModel& model, const Eigen::VectorXd& q);
// The same with the gripper at `gripper_closure` (0 open .. 1 closed) and `spread_rad` (Barrett;
// clamped to the gripper's spread limits). Without a gripper the closure is ignored.
std::vector<Capsule> RobotCapsules(const RobotModel& model, const Eigen::VectorXd& q,
                                   double gripper_closure, double spread_rad);

}  // namespace pbdvr::robot
