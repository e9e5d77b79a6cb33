#pragma once
// JSON files and the pose encoding shared by every pbdvr JSON format.

#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace pbdvr {

using Json = nlohmann::json;

// Parses a JSON file; errors name the file and the parser's position.
Json ReadJsonFile(const std::string& path);
// Pretty-printed (2 spaces), written atomically.
void WriteJsonFile(const std::string& path, const Json& value);

// Typed access with errors that name the file and the key path ("curve.json: 'knots[3]': ...").
double JsonNumber(const Json& j, const std::string& key, const std::string& source);
const Json& JsonRequire(const Json& j, const std::string& key, const std::string& source);

// A pose as {"t": [x, y, z], "q": [w, x, y, z]} (metres; unit quaternion).
Json PoseToJson(const Eigen::Isometry3d& pose);
Eigen::Isometry3d PoseFromJson(const Json& j, const std::string& source);

}  // namespace pbdvr
