#include "cli_robots.h"

#include "pbdvr/core/error.h"

namespace pbdvr::cli {
namespace {

// `why` is a Check*Name message: empty for a known name, else the usage error to report.
void ThrowIfUnknown(const std::string& why) {
  if (!why.empty()) throw UsageError(why);
}

}  // namespace

void CheckRobotArg(const std::string& name_or_path) {
  ThrowIfUnknown(robot::CheckRobotName(name_or_path));
}

robot::RobotModel RobotFromArg(const std::string& name_or_path) {
  CheckRobotArg(name_or_path);
  return robot::LoadRobotModel(name_or_path);
}

robot::MobileBaseModel MobileBaseFromArg(const std::string& name_or_path) {
  ThrowIfUnknown(robot::CheckMobileBaseName(name_or_path));
  return robot::LoadMobileBase(name_or_path);
}

}  // namespace pbdvr::cli
