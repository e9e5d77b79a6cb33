#include "pbdvr/grasp/barrett.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "pbdvr/core/error.h"

namespace pbdvr::grasp {

const std::array<std::string, kBarrettDofs>& BarrettDofNames() {
  static const std::array<std::string, kBarrettDofs> names = {"f3_thumb", "f1", "f2", "spread"};
  return names;
}

std::string BarrettConfig::Check() const {
  for (int i = 0; i < kBarrettDofs; ++i) {
    const auto k = static_cast<size_t>(i);
    if (source_joints[k] < 0 || source_joints[k] >= kNumJoints) {
      return fmt::format("{}: source joint out of range", BarrettDofNames()[k]);
    }
    if (!std::isfinite(gains[k]))
      return fmt::format("{}: gain must be finite", BarrettDofNames()[k]);
    if (!(std::isfinite(lower_rad[k]) && std::isfinite(upper_rad[k]) &&
          lower_rad[k] < upper_rad[k])) {
      return fmt::format("{}: limits must be finite with lower < upper", BarrettDofNames()[k]);
    }
  }
  if (!(distal_ratio >= 0.0 && distal_ratio <= 1.0)) return "distal_ratio must be in [0, 1]";
  if (!(distal_max_rad > 0.0)) return "distal_max_rad must be > 0";
  for (const auto& [from, to] : groups) {
    if (from < 1 || from > kNumGrasps || to < 1 || to > kNumGrasps) return "groups: labels 1..11";
  }
  return {};
}

BarrettConfig DefaultBarrettConfig() {
  constexpr double kDeg = std::numbers::pi / 180.0;
  BarrettConfig c;
  c.source_joints = {JointIndex("thumb_ip"), JointIndex("index_pip"), JointIndex("middle_pip"),
                     JointIndex("thumb_abduction")};
  // k_i = Barrett range / sensor range: 140 deg flexion over 90 deg (thumb IP) and 100 deg
  // (PIP); spread over thumb abduction chosen so a tripod (~0.8 rad) opens about 55 deg.
  c.gains = {140.0 / 90.0, 1.4, 1.4, 1.2};
  c.lower_rad = {0.0, 0.0, 0.0, 0.0};
  c.upper_rad = {140 * kDeg, 140 * kDeg, 140 * kDeg, 180 * kDeg};
  c.groups = {{8, 10}, {9, 10}, {11, 10}};
  return c;
}

BarrettConfig BarrettConfigFromJson(const Json& j, const std::string& source) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  BarrettConfig c = DefaultBarrettConfig();
  if (!j.is_object()) Fail("{}: Barrett config must be a JSON object", source);
  const Json& dofs = JsonRequire(j, "dofs", source);
  if (!dofs.is_object())
    Fail("{}: 'dofs' must be an object keyed by f3_thumb, f1, f2, spread", source);
  for (int i = 0; i < kBarrettDofs; ++i) {
    const auto k = static_cast<size_t>(i);
    const std::string& name = BarrettDofNames()[k];
    const std::string where = source + ": 'dofs." + name + "'";
    const Json& d = JsonRequire(dofs, name, source + ": 'dofs'");
    const Json& joint = JsonRequire(d, "source_joint", where);
    const int idx = joint.is_string() ? JointIndex(joint.get<std::string>()) : -1;
    if (idx < 0) Fail("{}: 'source_joint' must be a glove joint name", where);
    c.source_joints[k] = idx;
    c.gains[k] = JsonNumber(d, "gain", where);
    c.lower_rad[k] = JsonNumber(d, "lower_deg", where) * kDeg;
    c.upper_rad[k] = JsonNumber(d, "upper_deg", where) * kDeg;
  }
  if (j.contains("distal_ratio")) c.distal_ratio = JsonNumber(j, "distal_ratio", source);
  if (j.contains("distal_max_deg"))
    c.distal_max_rad = JsonNumber(j, "distal_max_deg", source) * kDeg;
  if (j.contains("groups")) {
    const Json& g = j["groups"];
    if (!g.is_object()) Fail("{}: 'groups' must map a label to a label", source);
    c.groups.clear();
    for (const auto& [from, to] : g.items()) {
      const int a = ParseGraspLabel(from);
      const int b = to.is_number_integer() ? to.get<int>()
                    : to.is_string()       ? ParseGraspLabel(to.get<std::string>())
                                           : 0;
      if (a == 0 || b < 1 || b > kNumGrasps)
        Fail("{}: 'groups.{}': unknown grasp label", source, from);
      c.groups[a] = b;
    }
  }
  if (const std::string why = c.Check(); !why.empty()) Fail("{}: {}", source, why);
  return c;
}

BarrettConfig ReadBarrettConfig(const std::string& path) {
  return BarrettConfigFromJson(ReadJsonFile(path), path);
}

Json BarrettConfigToJson(const BarrettConfig& c) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  Json j;
  for (int i = 0; i < kBarrettDofs; ++i) {
    const auto k = static_cast<size_t>(i);
    j["dofs"][BarrettDofNames()[k]] = {
        {"source_joint", std::string(JointNames()[static_cast<size_t>(c.source_joints[k])])},
        {"gain", c.gains[k]},
        {"lower_deg", c.lower_rad[k] / kDeg},
        {"upper_deg", c.upper_rad[k] / kDeg}};
  }
  j["distal_ratio"] = c.distal_ratio;
  j["distal_max_deg"] = c.distal_max_rad / kDeg;
  j["groups"] = Json::object();
  for (const auto& [from, to] : c.groups) j["groups"][std::to_string(from)] = to;
  return j;
}

std::array<double, 3> BarrettDistal(const BarrettConfig& c,
                                    const std::array<double, kBarrettDofs>& joints) {
  std::array<double, 3> d{};
  for (size_t f = 0; f < 3; ++f) d[f] = std::min(c.distal_ratio * joints[f], c.distal_max_rad);
  return d;
}

BarrettPosture MapToBarrett(const BarrettConfig& c, const JointAngles& glove) {
  BarrettPosture b;
  for (size_t k = 0; k < kBarrettDofs; ++k) {
    const double theta = glove[static_cast<size_t>(c.source_joints[k])];
    if (!std::isfinite(theta))
      Fail("grasp mapping: joint {} is not finite",
           JointNames()[static_cast<size_t>(c.source_joints[k])]);
    const double v = c.gains[k] * theta;
    b.joints_rad[k] = std::clamp(v, c.lower_rad[k], c.upper_rad[k]);
    b.clamped[k] = b.joints_rad[k] != v;
  }
  b.distal_rad = BarrettDistal(c, b.joints_rad);
  return b;
}

int BarrettGroup(const BarrettConfig& c, int label) {
  auto it = c.groups.find(label);
  return it == c.groups.end() ? label : it->second;
}

const GraspDatabaseEntry& GraspDatabase::Query(const std::string& user, int label) const {
  auto u = users.find(user);
  if (u == users.end()) Fail("grasp database: no user '{}'", user);
  auto e = u->second.find(label);
  if (e == u->second.end()) Fail("grasp database: user '{}' has no grasp {}", user, label);
  return e->second;
}

GraspDatabase BuildGraspDatabase(const BarrettConfig& c, const std::vector<Posture>& postures) {
  GraspDatabase db;
  for (const auto& p : postures) {
    if (p.label < 1 || p.label > kNumGrasps) Fail("grasp database: posture without a grasp label");
    const int group = BarrettGroup(c, p.label);
    GraspDatabaseEntry& e = db.users[p.subject][group];
    e.label = group;
    const BarrettPosture b = MapToBarrett(c, p.angles_rad);
    for (size_t k = 0; k < kBarrettDofs; ++k) e.joints_rad[k] += b.joints_rad[k];
    ++e.samples;
  }
  // Means of clamped values stay within the limits (a convex combination).
  for (auto& [user, entries] : db.users) {
    for (auto& [label, e] : entries) {
      for (double& v : e.joints_rad) v /= e.samples;
    }
  }
  return db;
}

Json GraspDatabaseToJson(const GraspDatabase& db) {
  Json j;
  j["format"] = "pbdvr grasp database";
  j["dofs"] = BarrettDofNames();
  j["users"] = Json::object();
  for (const auto& [user, entries] : db.users) {
    Json list = Json::array();
    for (const auto& [label, e] : entries) {
      list.push_back({{"label", label},
                      {"name", std::string(Grasp(label).name)},
                      {"joints_rad", e.joints_rad},
                      {"samples", e.samples}});
    }
    j["users"][user] = list;
  }
  return j;
}

GraspDatabase GraspDatabaseFromJson(const Json& j, const std::string& source) {
  if (!j.is_object() || j.value("format", "") != "pbdvr grasp database") {
    Fail("{}: not a pbdvr grasp database", source);
  }
  GraspDatabase db;
  const Json& users = JsonRequire(j, "users", source);
  if (!users.is_object()) Fail("{}: 'users' must be an object", source);
  for (const auto& [user, list] : users.items()) {
    if (!list.is_array()) Fail("{}: 'users.{}' must be an array", source, user);
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string where = fmt::format("{}: 'users.{}[{}]'", source, user, i);
      GraspDatabaseEntry e;
      const Json& label = JsonRequire(list[i], "label", where);
      e.label = label.is_number_integer() ? label.get<int>() : 0;
      if (e.label < 1 || e.label > kNumGrasps) Fail("{}: 'label' must be 1..11", where);
      const Json& v = JsonRequire(list[i], "joints_rad", where);
      if (!v.is_array() || v.size() != kBarrettDofs)
        Fail("{}: 'joints_rad' must hold 4 numbers", where);
      for (size_t k = 0; k < kBarrettDofs; ++k) {
        if (!v[k].is_number() || !std::isfinite(v[k].get<double>()))
          Fail("{}: 'joints_rad' must be finite", where);
        e.joints_rad[k] = v[k].get<double>();
      }
      e.samples = list[i].value("samples", 0);
      db.users[user][e.label] = e;
    }
  }
  return db;
}

}  // namespace pbdvr::grasp
