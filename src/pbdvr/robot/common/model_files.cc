#include "pbdvr/robot/common/model_files.h"

#include <cmath>

#include "pbdvr/core/error.h"

namespace pbdvr::robot {

std::string RobotsDir() { return std::string(PBDVR_SOURCE_DIR) + "/datasets/robots"; }

double ModelNumber(const Json& j, const std::string& key, const std::string& where, double fallback,
                   bool required) {
  if (!j.contains(key)) {
    if (required) Fail("{}: missing '{}'", where, key);
    return fallback;
  }
  if (!j[key].is_number()) Fail("{}: '{}' must be a number", where, key);
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) Fail("{}: '{}' is not finite", where, key);
  return v;
}

}  // namespace pbdvr::robot
