#pragma once
// Robots, grippers and mobile bases named on the command line. The library says only that a
// name is unknown (pbdvr::Error); here, where the name was typed, that is a usage error (exit 2).
// A malformed model file stays an Error (exit 1).

#include <string>

#include "pbdvr/robot/arm/model.h"
#include "pbdvr/robot/mobile/mobile_base.h"

namespace pbdvr::cli {

// Throws UsageError with robot::CheckRobotName's message when `name_or_path` names no robot.
void CheckRobotArg(const std::string& name_or_path);
// CheckRobotArg, then robot::LoadRobotModel.
robot::RobotModel RobotFromArg(const std::string& name_or_path);
// The same for a mobile base (robot::CheckMobileBaseName, robot::LoadMobileBase).
robot::MobileBaseModel MobileBaseFromArg(const std::string& name_or_path);

}  // namespace pbdvr::cli
