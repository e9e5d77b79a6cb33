#include "pbdvr/robot/arm/model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/robot/arm/urdf.h"
#include "pbdvr/robot/common/model_files.h"

namespace pbdvr::robot {
namespace fs = std::filesystem;
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A file path for a name: an existing file as given, else datasets/robots/<name>.json or .urdf;
// empty when there is none.
std::string ResolveFile(const std::string& name_or_path, const std::string& relative_to) {
  if (fs::is_regular_file(name_or_path)) return name_or_path;
  if (!relative_to.empty() && fs::path(name_or_path).is_relative()) {
    const fs::path p = fs::path(relative_to).parent_path() / name_or_path;
    if (fs::is_regular_file(p)) return p.string();
  }
  for (const char* ext : {"", ".json", ".urdf"}) {
    const std::string p = RobotsDir() + "/" + name_or_path + ext;
    if (fs::is_regular_file(p)) return p;
  }
  return {};
}

std::string UnknownRobot(const std::string& name) {
  std::string names;
  for (const auto& n : KnownRobots()) names += (names.empty() ? "" : ", ") + n;
  std::string grippers;
  for (const auto& n : KnownGrippers()) grippers += (grippers.empty() ? "" : ", ") + n;
  return "unknown robot '" + name + "' (known: " + names +
         "; ARM+GRIPPER with a gripper of: " + grippers + "; or give a model file)";
}

RobotModel DhModelFromJson(const Json& j, const std::string& path) {
  RobotModel m;
  m.source = path;
  m.name = j.value("name", fs::path(path).stem().string());
  if (!j.contains("joints") || !j["joints"].is_array() || j["joints"].empty()) {
    Fail("{}: 'joints' must be a non-empty list", path);
  }
  int i = 0;
  for (const auto& jj : j["joints"]) {
    const std::string where = fmt::format("{}: joints[{}]", path, i++);
    if (!jj.is_object()) Fail("{}: must be an object", where);
    const std::string type = jj.value("type", "revolute");
    if (type != "revolute" && type != "prismatic") {
      Fail("{}: type must be revolute or prismatic, not '{}'", where, type);
    }
    const bool prismatic = type == "prismatic";
    const double unit = prismatic ? 1.0 : M_PI / 180.0;  // limits in deg for revolute
    Joint joint = DhJoint(jj.value("name", fmt::format("j{}", i)), prismatic,
                          ModelNumber(jj, "a", where, 0, true),
                          ModelNumber(jj, "alpha_deg", where, 0, true) * M_PI / 180.0,
                          ModelNumber(jj, "d", where, 0, true),
                          ModelNumber(jj, "theta_deg", where, 0, false) * M_PI / 180.0);
    joint.offset = ModelNumber(jj, "offset", where, 0, false) * unit;
    joint.lower = ModelNumber(jj, "lower", where, 0, true) * unit;
    joint.upper = ModelNumber(jj, "upper", where, 0, true) * unit;
    joint.max_velocity = ModelNumber(jj, "max_velocity", where, 1, false) * unit;
    joint.max_acceleration = ModelNumber(jj, "max_acceleration", where, 0, false) * unit;
    joint.link_radius_m = ModelNumber(jj, "link_radius", where, 0.04, false);
    if (joint.max_acceleration < 0) Fail("{}: max_acceleration must not be negative", where);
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

RobotModel LoadFile(const std::string& path, int depth);

RobotModel CompositionFromJson(const Json& j, const std::string& path, int depth) {
  if (depth > 4) Fail("{}: compositions nest too deeply", path);
  if (!j["arm"].is_string()) Fail("{}: 'arm' must be a robot name or file", path);
  const std::string arm_name = j["arm"].get<std::string>();
  const std::string arm_path = ResolveFile(arm_name, path);
  if (arm_path.empty()) Fail("{}: 'arm': unknown robot '{}'", path, arm_name);
  RobotModel arm = LoadFile(arm_path, depth + 1);
  if (!j.contains("gripper")) Fail("{}: missing 'gripper'", path);
  if (!j["gripper"].is_string()) Fail("{}: 'gripper' must be a gripper name or file", path);
  std::string gripper_name = j["gripper"].get<std::string>();
  if (fs::path(gripper_name).is_relative() && !fs::is_regular_file(gripper_name)) {
    const fs::path p = fs::path(path).parent_path() / gripper_name;
    if (fs::is_regular_file(p)) gripper_name = p.string();
  }
  if (const std::string why = CheckGripperName(gripper_name); !why.empty()) {
    Fail("{}: 'gripper': {}", path, why);
  }
  Gripper gripper = LoadGripper(gripper_name);
  const Eigen::Isometry3d flange_from_gripper = j.contains("flange_from_gripper")
                                                    ? PoseFromJson(j["flange_from_gripper"], path)
                                                    : Eigen::Isometry3d::Identity();
  RobotModel m = MountGripper(std::move(arm), std::move(gripper), flange_from_gripper);
  m.name = j.value("name", fs::path(path).stem().string());
  m.source = path;
  return m;
}

RobotModel LoadFile(const std::string& path, int depth) {
  if (EndsWith(path, ".urdf")) return LoadUrdfRobot(path, UrdfOptions{});
  const Json j = ReadJsonFile(path);
  if (!j.is_object()) Fail("{}: a robot model must be a JSON object", path);
  if (j.contains("fingers")) {
    Fail("{}: is a gripper, not an arm: mount it on one (e.g. puma560+{})", path,
         fs::path(path).stem().string());
  }
  if (j.contains("arm")) return CompositionFromJson(j, path, depth);
  if (!j.contains("joints")) Fail("{}: neither an arm ('joints') nor a composition ('arm')", path);
  return DhModelFromJson(j, path);
}

}  // namespace

Eigen::Isometry3d Joint::Transform(double q) const {
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  if (prismatic) {
    motion.translation() = (q + offset) * axis;
  } else {
    motion.linear() = Eigen::AngleAxisd(q + offset, axis).toRotationMatrix();
  }
  return parent_from_origin * motion * origin_from_child;
}

Joint DhJoint(std::string name, bool prismatic, double a_m, double alpha_rad, double d_m,
              double theta_rad) {
  Joint j;
  j.name = std::move(name);
  j.prismatic = prismatic;
  j.axis = Eigen::Vector3d::UnitZ();
  Eigen::Isometry3d post = Eigen::Isometry3d::Identity();
  if (prismatic) post.linear() = Eigen::AngleAxisd(theta_rad, Eigen::Vector3d::UnitZ()).matrix();
  // Tz(d) Tx(a) Rx(alpha) after the optional fixed Rz(theta).
  post.translation() = Eigen::Vector3d(0, 0, d_m) + post.linear() * Eigen::Vector3d(a_m, 0, 0);
  post.linear() = post.linear() * Eigen::AngleAxisd(alpha_rad, Eigen::Vector3d::UnitX()).matrix();
  j.origin_from_child = post;
  return j;
}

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
    const std::string ext = e.path().extension().string();
    if (ext == ".urdf") {
      names.push_back(e.path().stem().string());
    } else if (ext == ".json") {
      // Arms and compositions only: grippers and mobile bases live in the same folder.
      try {
        const Json j = ReadJsonFile(e.path().string());
        if (j.is_object() && !j.contains("fingers") &&
            (j.contains("joints") || j.contains("arm"))) {
          names.push_back(e.path().stem().string());
        }
      } catch (const Error&) {
      }
    }
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

RobotModel MountGripper(RobotModel arm, Gripper gripper,
                        const Eigen::Isometry3d& flange_from_gripper) {
  for (Finger& f : gripper.fingers) f.flange_from_base = flange_from_gripper * f.flange_from_base;
  gripper.flange_from_tcp = flange_from_gripper * gripper.flange_from_tcp;
  gripper.palm_a_m = flange_from_gripper * gripper.palm_a_m;
  gripper.palm_b_m = flange_from_gripper * gripper.palm_b_m;
  arm.flange_from_tool = gripper.flange_from_tcp;
  arm.name = arm.name + "+" + gripper.name;
  arm.gripper = std::move(gripper);
  return arm;
}

std::string CheckRobotName(const std::string& name_or_path) {
  if (name_or_path.empty()) return "empty robot name";
  if (!ResolveFile(name_or_path, "").empty()) return {};
  const size_t plus = name_or_path.find('+');
  if (plus == std::string::npos) return UnknownRobot(name_or_path);
  const std::string arm_name = name_or_path.substr(0, plus);
  if (ResolveFile(arm_name, "").empty()) return UnknownRobot(arm_name);
  return CheckGripperName(name_or_path.substr(plus + 1));
}

RobotModel LoadRobotModel(const std::string& name_or_path) {
  if (const std::string why = CheckRobotName(name_or_path); !why.empty()) throw Error(why);
  const std::string path = ResolveFile(name_or_path, "");
  if (!path.empty()) return LoadFile(path, 0);
  const size_t plus = name_or_path.find('+');
  RobotModel m = MountGripper(LoadFile(ResolveFile(name_or_path.substr(0, plus), ""), 0),
                              LoadGripper(name_or_path.substr(plus + 1)));
  m.source = name_or_path;
  return m;
}

}  // namespace pbdvr::robot
