#include "cli_robots.h"

#include "cli_options.h"

#include "pbdvr/core/error.h"

namespace pbdvr::cli {

void CheckRobotArg(const std::string& name_or_path) {
  RequireValid(robot::CheckRobotName(name_or_path));
}

robot::RobotModel RobotFromArg(const std::string& name_or_path) {
  CheckRobotArg(name_or_path);
  return robot::LoadRobotModel(name_or_path);
}

robot::MobileBaseModel MobileBaseFromArg(const std::string& name_or_path) {
  RequireValid(robot::CheckMobileBaseName(name_or_path));
  return robot::LoadMobileBase(name_or_path);
}

}  // namespace pbdvr::cli
