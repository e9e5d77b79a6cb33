#include "pbdvr/robot/model.h"

#include <cmath>
#include <filesystem>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"

namespace pbdvr::robot {
namespace fs = std::filesystem;
namespace {

std::string RobotsDir() { return std::string(PBDVR_SOURCE_DIR) + "/datasets/robots"; }

double Get(const Json& j, const std::string& key, const std::string& where, double fallback,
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

}  // namespace

Eigen::VectorXd RobotModel::Lower() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints[static_cast<size_t>(i)].lower;
  return v;
}
Eigen::VectorXd RobotModel::Upper() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints[static_cast<size_t>(i)].upper;
  return v;
}
Eigen::VectorXd RobotModel::MaxVelocity() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints[static_cast<size_t>(i)].max_velocity;
  return v;
}
Eigen::VectorXd RobotModel::Home() const { return 0.5 * (Lower() + Upper()); }

std::vector<std::string> KnownRobots() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(RobotsDir(), ec)) {
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

RobotModel LoadRobotModel(const std::string& name_or_path) {
  std::string path = name_or_path;
  if (!fs::exists(path)) {
    path = RobotsDir() + "/" + name_or_path + ".json";
    if (!fs::exists(path)) {
      std::string names;
      for (const auto& n : KnownRobots()) names += (names.empty() ? "" : ", ") + n;
      throw UsageError("unknown robot '" + name_or_path + "' (known: " + names +
                       "; or give a model file)");
    }
  }
  const Json j = ReadJsonFile(path);
  RobotModel m;
  m.source = path;
  if (!j.is_object()) Fail("{}: a robot model must be a JSON object", path);
  m.name = j.value("name", fs::path(path).stem().string());
  if (!j.contains("joints") || !j["joints"].is_array() || j["joints"].empty()) {
    Fail("{}: 'joints' must be a non-empty list", path);
  }
  int i = 0;
  for (const auto& jj : j["joints"]) {
    const std::string where = fmt::format("{}: joints[{}]", path, i++);
    if (!jj.is_object()) Fail("{}: must be an object", where);
    Joint joint;
    joint.name = jj.value("name", fmt::format("j{}", i));
    const std::string type = jj.value("type", "revolute");
    if (type != "revolute" && type != "prismatic") {
      Fail("{}: type must be revolute or prismatic, not '{}'", where, type);
    }
    joint.prismatic = type == "prismatic";
    const double unit = joint.prismatic ? 1.0 : M_PI / 180.0;  // limits in deg for revolute
    joint.a_m = Get(jj, "a", where, 0, true);
    joint.alpha_rad = Get(jj, "alpha_deg", where, 0, true) * M_PI / 180.0;
    joint.d_m = Get(jj, "d", where, 0, true);
    joint.offset = Get(jj, "offset", where, 0, false) * unit;
    joint.lower = Get(jj, "lower", where, 0, true) * unit;
    joint.upper = Get(jj, "upper", where, 0, true) * unit;
    joint.max_velocity = Get(jj, "max_velocity", where, 1, false) * unit;
    joint.link_radius_m = Get(jj, "link_radius", where, 0.04, false);
    if (!(joint.lower < joint.upper)) Fail("{}: lower limit must be below upper", where);
    if (!(joint.max_velocity > 0)) Fail("{}: max_velocity must be positive", where);
    if (joint.link_radius_m < 0) Fail("{}: link_radius must not be negative", where);
    m.joints.push_back(joint);
  }
  if (j.contains("base_from_link0")) m.base_from_link0 = PoseFromJson(j["base_from_link0"], path);
  if (j.contains("flange_from_tool"))
    m.flange_from_tool = PoseFromJson(j["flange_from_tool"], path);
  return m;
}

}  // namespace pbdvr::robot
