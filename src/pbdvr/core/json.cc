#include "pbdvr/core/json.h"

#include <cmath>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"

namespace pbdvr {

Json ReadJsonFile(const std::string& path) {
  const std::string text = ReadFile(path);
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    Fail("{}: not valid JSON: {}", path, e.what());
  }
}

void WriteJsonFile(const std::string& path, const Json& value) {
  WriteFileAtomic(path, value.dump(2) + "\n");
}

const Json& JsonRequire(const Json& j, const std::string& key, const std::string& source) {
  if (!j.is_object() || !j.contains(key)) Fail("{}: missing key '{}'", source, key);
  return j.at(key);
}

double JsonNumber(const Json& j, const std::string& key, const std::string& source) {
  const Json& v = JsonRequire(j, key, source);
  if (!v.is_number()) Fail("{}: '{}' must be a number", source, key);
  const double d = v.get<double>();
  if (!std::isfinite(d)) Fail("{}: '{}' is not finite", source, key);
  return d;
}

Json PoseToJson(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d t = pose.translation();
  Eigen::Quaterniond q(pose.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // one canonical sign
  return Json{{"t", {t.x(), t.y(), t.z()}}, {"q", {q.w(), q.x(), q.y(), q.z()}}};
}

Eigen::Isometry3d PoseFromJson(const Json& j, const std::string& source) {
  const Json& t = JsonRequire(j, "t", source);
  const Json& q = JsonRequire(j, "q", source);
  if (!t.is_array() || t.size() != 3) Fail("{}: pose 't' must be [x, y, z]", source);
  if (!q.is_array() || q.size() != 4) Fail("{}: pose 'q' must be [w, x, y, z]", source);
  for (const auto& v : t) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) Fail("{}: pose 't' not finite", source);
  }
  for (const auto& v : q) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) Fail("{}: pose 'q' not finite", source);
  }
  Eigen::Quaterniond quat(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(),
                          q[3].get<double>());
  if (std::abs(quat.norm() - 1.0) > 1e-3) {
    Fail("{}: pose quaternion has norm {:.6f}, expected 1", source, quat.norm());
  }
  quat.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = quat.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(t[0].get<double>(), t[1].get<double>(), t[2].get<double>());
  return pose;
}

}  // namespace pbdvr
