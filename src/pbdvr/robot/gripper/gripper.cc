#include "pbdvr/robot/gripper/gripper.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/robot/common/model_files.h"

namespace pbdvr::robot {
namespace fs = std::filesystem;
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d Vector(const Json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key)) Fail("{}: missing '{}'", where, key);
  const Json& v = j[key];
  if (!v.is_array() || v.size() != 3) Fail("{}: '{}' must be [x, y, z]", where, key);
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    if (!v[static_cast<size_t>(i)].is_number()) Fail("{}: '{}' must hold numbers", where, key);
    out[i] = v[static_cast<size_t>(i)].get<double>();
    if (!std::isfinite(out[i])) Fail("{}: '{}' is not finite", where, key);
  }
  return out;
}

Eigen::Isometry3d Motion(const FingerJoint& j, double value) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  if (j.type == FingerJoint::Type::kRevolute) {
    m.linear() = Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
  } else if (j.type == FingerJoint::Type::kPrismatic) {
    m.translation() = value * j.axis;
  }
  return m;
}

void CheckState(const Gripper& g, double closure, double spread_rad) {
  if (!std::isfinite(closure)) Fail("gripper {}: closure is not finite", g.name);
  if (!std::isfinite(spread_rad)) Fail("gripper {}: spread is not finite", g.name);
}

// Smallest circle around 2-D points, by brute force over the circles through two points (as a
// diameter) and three points (circumcircle): the minimum circle is one of them.
double EnclosingDiameter(const std::vector<Eigen::Vector2d>& p) {
  if (p.size() < 2) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  auto encloses = [&](const Eigen::Vector2d& c, double r) {
    return std::all_of(p.begin(), p.end(),
                       [&](const auto& x) { return (x - c).norm() <= r + 1e-12; });
  };
  for (size_t i = 0; i < p.size(); ++i) {
    for (size_t j = i + 1; j < p.size(); ++j) {
      const Eigen::Vector2d c = 0.5 * (p[i] + p[j]);
      const double r = 0.5 * (p[i] - p[j]).norm();
      if (2 * r < best && encloses(c, r)) best = 2 * r;
      for (size_t k = j + 1; k < p.size(); ++k) {
        const Eigen::Vector2d b = p[j] - p[i], d = p[k] - p[i];
        const double den = 2 * (b.x() * d.y() - b.y() * d.x());
        if (std::abs(den) < 1e-15) continue;  // collinear: covered by the pairs
        const Eigen::Vector2d u((d.y() * b.squaredNorm() - b.y() * d.squaredNorm()) / den,
                                (b.x() * d.squaredNorm() - d.x() * b.squaredNorm()) / den);
        const double rr = u.norm();
        if (2 * rr < best && encloses(p[i] + u, rr)) best = 2 * rr;
      }
    }
  }
  return best;
}

FingerJoint FingerJointFromJson(const Json& jj, const std::string& jw) {
  if (!jj.is_object()) Fail("{}: must be an object", jw);
  FingerJoint joint;
  const std::string type = jj.value("type", "fixed");
  if (type == "fixed") {
    joint.type = FingerJoint::Type::kFixed;
  } else if (type == "revolute") {
    joint.type = FingerJoint::Type::kRevolute;
    joint.open_value = ModelNumber(jj, "open_deg", jw, 0, true) * kDeg;
    joint.closed_value = ModelNumber(jj, "closed_deg", jw, 0, true) * kDeg;
  } else if (type == "prismatic") {
    joint.type = FingerJoint::Type::kPrismatic;
    joint.open_value = ModelNumber(jj, "open", jw, 0, true);
    joint.closed_value = ModelNumber(jj, "closed", jw, 0, true);
  } else {
    Fail("{}: type must be fixed, revolute or prismatic, not '{}'", jw, type);
  }
  if (joint.type != FingerJoint::Type::kFixed) {
    joint.axis = Vector(jj, "axis", jw);
    if (joint.axis.norm() < 1e-9) Fail("{}: 'axis' must not be zero", jw);
    joint.axis.normalize();
  }
  joint.link_m = jj.contains("link") ? Vector(jj, "link", jw) : Eigen::Vector3d::Zero();
  joint.radius_m = ModelNumber(jj, "radius", jw, 0.01, false);
  if (joint.radius_m < 0) Fail("{}: 'radius' must not be negative", jw);
  return joint;
}

// fingers[f] of the gripper file `path`.
Finger FingerFromJson(const Json& jf, const std::string& path, size_t f) {
  const std::string where = fmt::format("{}: fingers[{}]", path, f);
  if (!jf.is_object()) Fail("{}: must be an object", where);
  Finger finger;
  finger.name = jf.value("name", fmt::format("finger {}", f + 1));
  finger.flange_from_base = PoseFromJson(JsonRequire(jf, "base", where), where);
  finger.spread_sign = ModelNumber(jf, "spread_sign", where, 0, false);
  const Json& joints = JsonRequire(jf, "joints", where);
  if (!joints.is_array() || joints.empty()) Fail("{}: 'joints' must be a non-empty list", where);
  for (size_t k = 0; k < joints.size(); ++k) {
    finger.joints.push_back(FingerJointFromJson(joints[k], fmt::format("{}.joints[{}]", where, k)));
  }
  return finger;
}

// The optional "spread" entry: the limits and default of the finger spread.
void SpreadFromJson(const Json& spread, const std::string& path, Gripper* g) {
  const std::string where = path + ": spread";
  g->spread_lower_rad = ModelNumber(spread, "lower_deg", where, 0, true) * kDeg;
  g->spread_upper_rad = ModelNumber(spread, "upper_deg", where, 0, true) * kDeg;
  g->default_spread_rad = ModelNumber(spread, "default_deg", where, 0, false) * kDeg;
  if (!(g->spread_lower_rad <= g->spread_upper_rad)) Fail("{}: lower_deg above upper_deg", where);
  if (g->default_spread_rad < g->spread_lower_rad || g->default_spread_rad > g->spread_upper_rad) {
    Fail("{}: default_deg outside the limits", where);
  }
}

Gripper GripperFromJson(const Json& j, const std::string& path) {
  if (!j.is_object()) Fail("{}: a gripper must be a JSON object", path);
  Gripper g;
  g.source = path;
  g.name = j.value("name", fs::path(path).stem().string());
  g.kind = j.value("kind", "");
  g.description = j.value("description", "");
  if (g.kind != "parallel_jaw" && g.kind != "barrett" && g.kind != "asi") {
    Fail("{}: 'kind' must be parallel_jaw, barrett or asi, not '{}'", path, g.kind);
  }
  g.flange_from_tcp = PoseFromJson(JsonRequire(j, "flange_from_tcp", path), path);
  const Json& palm = JsonRequire(j, "palm", path);
  const std::string palm_where = path + ": palm";
  g.palm_a_m = Vector(palm, "a", palm_where);
  g.palm_b_m = Vector(palm, "b", palm_where);
  g.palm_radius_m = ModelNumber(palm, "radius", palm_where, 0, true);
  if (!(g.palm_radius_m > 0)) Fail("{}: 'radius' must be positive", palm_where);
  if (j.contains("spread")) SpreadFromJson(j["spread"], path, &g);
  const Json& fingers = JsonRequire(j, "fingers", path);
  if (!fingers.is_array() || fingers.empty()) Fail("{}: 'fingers' must be a non-empty list", path);
  for (size_t f = 0; f < fingers.size(); ++f)
    g.fingers.push_back(FingerFromJson(fingers[f], path, f));
  g.max_opening_m = FingertipSpan(g, 0.0, g.default_spread_rad);
  return g;
}

}  // namespace

std::vector<std::vector<Eigen::Vector3d>> FingerPoints(const Gripper& g,
                                                       const std::vector<double>& closures,
                                                       double spread_rad) {
  if (closures.size() != g.fingers.size()) {
    Fail("gripper {}: {} closures for {} fingers", g.name, closures.size(), g.fingers.size());
  }
  for (double c : closures) CheckState(g, c, spread_rad);
  spread_rad = std::clamp(spread_rad, g.spread_lower_rad, g.spread_upper_rad);
  std::vector<std::vector<Eigen::Vector3d>> out;
  out.reserve(g.fingers.size());
  for (size_t i = 0; i < g.fingers.size(); ++i) {
    const Finger& f = g.fingers[i];
    const double closure = std::clamp(closures[i], 0.0, 1.0);
    Eigen::Isometry3d t = f.flange_from_base;
    t.linear() = t.linear() *
                 Eigen::AngleAxisd(f.spread_sign * spread_rad, Eigen::Vector3d::UnitZ()).matrix();
    std::vector<Eigen::Vector3d> points{t.translation()};
    for (const FingerJoint& j : f.joints) {
      t = t * Motion(j, j.Value(closure));
      t.translation() += t.linear() * j.link_m;
      points.push_back(t.translation());
    }
    out.push_back(std::move(points));
  }
  return out;
}

std::vector<std::vector<Eigen::Vector3d>> FingerPoints(const Gripper& g, double closure,
                                                       double spread_rad) {
  CheckState(g, closure, spread_rad);
  return FingerPoints(g, std::vector<double>(g.fingers.size(), closure), spread_rad);
}

std::vector<Eigen::Vector3d> FingerTips(const Gripper& g, double closure, double spread_rad) {
  std::vector<Eigen::Vector3d> tips;
  for (const auto& points : FingerPoints(g, closure, spread_rad)) tips.push_back(points.back());
  return tips;
}

std::vector<GripperSegment> GripperSegments(const Gripper& g, double closure, double spread_rad) {
  std::vector<GripperSegment> out;
  out.push_back({g.palm_a_m, g.palm_b_m, g.palm_radius_m, "palm"});
  const auto fingers = FingerPoints(g, closure, spread_rad);
  for (size_t f = 0; f < fingers.size(); ++f) {
    for (size_t k = 0; k + 1 < fingers[f].size(); ++k) {
      const double r = g.fingers[f].joints[k].radius_m;
      if (r <= 0 || (fingers[f][k + 1] - fingers[f][k]).norm() < 1e-9) continue;
      out.push_back({fingers[f][k], fingers[f][k + 1], r,
                     fmt::format("{} link {}", g.fingers[f].name, k + 1)});
    }
  }
  return out;
}

double FingertipSpan(const Gripper& g, double closure, double spread_rad) {
  const Eigen::Matrix3d r = g.flange_from_tcp.linear();
  std::vector<Eigen::Vector2d> projected;
  for (const Eigen::Vector3d& tip : FingerTips(g, closure, spread_rad)) {
    const Eigen::Vector3d local = r.transpose() * (tip - g.flange_from_tcp.translation());
    projected.emplace_back(local.x(), local.y());
  }
  return EnclosingDiameter(projected);
}

std::vector<std::string> KnownGrippers() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(RobotsDir(), ec)) {
    if (e.path().extension() != ".json") continue;
    try {
      const Json j = ReadJsonFile(e.path().string());
      if (j.is_object() && j.contains("fingers")) names.push_back(e.path().stem().string());
    } catch (const Error&) {
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string CheckGripperName(const std::string& name_or_path) {
  if (fs::is_regular_file(name_or_path)) return {};
  const std::vector<std::string> known = KnownGrippers();
  if (std::find(known.begin(), known.end(), name_or_path) != known.end()) return {};
  std::string names;
  for (const auto& n : known) names += (names.empty() ? "" : ", ") + n;
  return "unknown gripper '" + name_or_path + "' (known: " + names + "; or give a gripper file)";
}

Gripper LoadGripper(const std::string& name_or_path) {
  if (const std::string why = CheckGripperName(name_or_path); !why.empty()) throw Error(why);
  std::string path = name_or_path;
  if (!fs::is_regular_file(path)) path = RobotsDir() + "/" + name_or_path + ".json";
  const Json j = ReadJsonFile(path);
  if (j.is_object() && !j.contains("fingers")) Fail("{}: not a gripper (no 'fingers')", path);
  return GripperFromJson(j, path);
}

}  // namespace pbdvr::robot
