#pragma once
// A robot model as plain data for inspection (`pbdvr robot-model`): joints with their limits,
// the link frames, tool pose, capsules and, with a gripper, its fingertips at one joint vector
// and gripper closure.

#include <string>

#include <Eigen/Core>

#include "pbdvr/core/json.h"
#include "pbdvr/robot/arm/model.h"

namespace pbdvr::robot {

struct ModelInfo {
  Json json;            // {"robot", "source", "dof", "joints", "q", "base_from_tool", ...}
  std::string summary;  // one line
};

// q in rad (m for prismatic joints), within the limits and finite, else pbdvr::Error naming the
// joint; closure in [0, 1] and spread within the gripper's limits.
ModelInfo DescribeModel(const RobotModel& model, const Eigen::VectorXd& q, double closure,
                        double spread_rad);

}  // namespace pbdvr::robot
