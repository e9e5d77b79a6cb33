#pragma once
// Helpers shared by the readers of robot and gripper model files (model.cc, gripper.cc).

#include <string>

#include "pbdvr/core/json.h"

namespace pbdvr::robot {

// datasets/robots in the source tree: where bundled models are found by name.
std::string RobotsDir();

// The finite number j[key]; `fallback` when the key is absent and not `required`. Throws
// pbdvr::Error naming `where` and the key otherwise.
double ModelNumber(const Json& j, const std::string& key, const std::string& where, double fallback,
                   bool required);

}  // namespace pbdvr::robot
