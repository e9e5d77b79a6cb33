#include "pbdvr/robot/mobile/mobile_base.h"

#include <cmath>
#include <filesystem>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/robot/arm/kinematics.h"

namespace pbdvr::robot {
namespace fs = std::filesystem;
namespace {

double Positive(const Json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key)) Fail("{}: missing '{}'", where, key);
  if (!j[key].is_number()) Fail("{}: '{}' must be a number", where, key);
  const double v = j[key].get<double>();
  if (!std::isfinite(v) || v <= 0) Fail("{}: '{}' must be a positive finite number", where, key);
  return v;
}

Eigen::VectorXd Degrees(const Json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_array() || j[key].empty()) {
    Fail("{}: 'carried_arm.{}' must be a non-empty list of joint angles (deg)", where, key);
  }
  Eigen::VectorXd q(static_cast<Eigen::Index>(j[key].size()));
  for (size_t i = 0; i < j[key].size(); ++i) {
    const Json& v = j[key][i];
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      Fail("{}: 'carried_arm.{}[{}]' must be a finite number", where, key, i);
    }
    q[static_cast<Eigen::Index>(i)] = v.get<double>() * M_PI / 180.0;
  }
  return q;
}

// datasets/robots/<name>.json, where a base name is looked up.
std::string BaseFileOfName(const std::string& name) {
  return std::string(PBDVR_SOURCE_DIR) + "/datasets/robots/" + name + ".json";
}

}  // namespace

std::string CheckMobileBaseName(const std::string& name_or_path) {
  if (fs::exists(name_or_path) || fs::exists(BaseFileOfName(name_or_path))) return {};
  return "unknown mobile base '" + name_or_path + "' (known: nomad200; or give a model file)";
}

MobileBaseModel LoadMobileBase(const std::string& name_or_path) {
  if (const std::string why = CheckMobileBaseName(name_or_path); !why.empty()) throw Error(why);
  const std::string path = fs::exists(name_or_path) ? name_or_path : BaseFileOfName(name_or_path);
  const Json j = ReadJsonFile(path);
  if (!j.is_object()) Fail("{}: a mobile base model must be a JSON object", path);
  if (j.value("kind", "") != "mobile_base") Fail("{}: 'kind' must be \"mobile_base\"", path);
  MobileBaseModel m;
  m.source = path;
  m.name = j.value("name", fs::path(path).stem().string());
  m.drive = j.value("drive", "synchronous");
  m.radius_m = Positive(j, "radius_m", path);
  m.height_m = Positive(j, "height_m", path);
  m.footprint_radius_m =
      j.contains("footprint_radius_m") ? Positive(j, "footprint_radius_m", path) : m.radius_m;
  if (j.contains("max_speed_mps")) Fail("{}: 'max_speed_mps' was renamed 'max_speed_m_s'", path);
  m.max_speed_m_s = Positive(j, "max_speed_m_s", path);
  m.max_turn_rate_rad_s = Positive(j, "max_turn_rate_deg_s", path) * M_PI / 180.0;
  if (!j.contains("base_from_arm")) Fail("{}: missing 'base_from_arm'", path);
  m.base_from_arm = PoseFromJson(j["base_from_arm"], path);
  if (!j.contains("carried_arm") || !j["carried_arm"].is_object())
    Fail("{}: missing object 'carried_arm'", path);
  const Json& arm = j["carried_arm"];
  if (!arm.contains("model") || !arm["model"].is_string()) {
    Fail("{}: 'carried_arm.model' must be a robot model name", path);
  }
  m.arm_model = arm["model"].get<std::string>();
  m.folded_q = Degrees(arm, "folded_deg", path);
  m.ready_q = Degrees(arm, "ready_deg", path);
  if (m.folded_q.size() != m.ready_q.size()) {
    Fail("{}: 'carried_arm.folded_deg' and 'carried_arm.ready_deg' differ in length", path);
  }
  return m;
}

Eigen::Isometry3d WorldFromBase(const BasePose& pose) {
  Eigen::Isometry3d world_from_base = Eigen::Isometry3d::Identity();
  world_from_base.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, 0.0);
  world_from_base.linear() = Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()).matrix();
  return world_from_base;
}

Eigen::Isometry3d WorldFromArmBase(const MobileBaseModel& base, const BasePose& pose) {
  return WorldFromBase(pose) * base.base_from_arm;
}

Eigen::Isometry3d WorldFromTool(const MobileBaseModel& base, const RobotModel& arm,
                                const BasePose& pose, const Eigen::VectorXd& q) {
  return WorldFromArmBase(base, pose) * ForwardKinematics(arm, q);
}

BasePose UnicycleStep(const BasePose& pose, double v_m_s, double omega_rad_s, double dt_s) {
  BasePose next = pose;
  const double dtheta = omega_rad_s * dt_s;
  if (std::abs(dtheta) < 1e-9) {
    // Straight (the arc formula's limit): avoids dividing by a vanishing turn.
    next.x_m += v_m_s * dt_s * std::cos(pose.yaw_rad + 0.5 * dtheta);
    next.y_m += v_m_s * dt_s * std::sin(pose.yaw_rad + 0.5 * dtheta);
  } else {
    const double r = v_m_s / omega_rad_s;
    next.x_m += r * (std::sin(pose.yaw_rad + dtheta) - std::sin(pose.yaw_rad));
    next.y_m -= r * (std::cos(pose.yaw_rad + dtheta) - std::cos(pose.yaw_rad));
  }
  next.yaw_rad = pose.yaw_rad + dtheta;
  return next;
}

double ArmHorizontalExtent(const MobileBaseModel& base, const RobotModel& arm,
                           const Eigen::VectorXd& q) {
  const auto frames = LinkFrames(arm, q);
  double extent = 0.0;
  // Segment k joins frame k and k+1 and is the capsule of the link moved by joint k (the tool
  // segment uses the last link's radius).
  for (size_t k = 0; k + 1 < frames.size(); ++k) {
    const size_t joint = std::min(k, arm.joints.size() - 1);
    const double radius = arm.joints[joint].link_radius_m;
    for (const auto* f : {&frames[k], &frames[k + 1]}) {
      const Eigen::Vector3d p = base.base_from_arm * f->translation();
      extent = std::max(extent, p.head<2>().norm() + radius);
    }
  }
  return extent;
}

JointMotion InterpolateJoints(const RobotModel& arm, const Eigen::VectorXd& q_from,
                              const Eigen::VectorXd& q_to, int steps) {
  if (q_from.size() != arm.dof() || q_to.size() != arm.dof()) {
    Fail("arm '{}' has {} joints, postures have {} and {}", arm.name, arm.dof(), q_from.size(),
         q_to.size());
  }
  if (steps < 1) Fail("joint interpolation needs at least one step");
  JointMotion motion;
  const Eigen::VectorXd lower = arm.Lower(), upper = arm.Upper();
  for (int k = 0; k <= steps; ++k) {
    const double s = static_cast<double>(k) / steps;
    Eigen::VectorXd q = (1.0 - s) * q_from + s * q_to;
    const bool ok =
        ((q.array() >= lower.array() - 1e-12) && (q.array() <= upper.array() + 1e-12)).all();
    if (!ok && motion.within_limits) {
      motion.within_limits = false;
      motion.first_violation = k;
    }
    motion.q.push_back(std::move(q));
  }
  motion.duration_s = ((q_to - q_from).cwiseAbs().array() / arm.MaxVelocity().array()).maxCoeff();
  return motion;
}

}  // namespace pbdvr::robot
