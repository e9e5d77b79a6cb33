#include "pbdvr/robot/common/model_files.h"

#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/error.h"

namespace pbdvr::robot {

// fmt, not std::string's operator+ on a temporary: GCC 12 takes that for an out-of-bounds memcpy
// (-Warray-bounds, the false positive -Wno-restrict silences for -Wrestrict).
std::string RobotsDir() { return fmt::format("{}/datasets/robots", PBDVR_SOURCE_DIR); }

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
