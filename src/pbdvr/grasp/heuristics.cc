#include "pbdvr/grasp/heuristics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "pbdvr/core/error.h"

namespace pbdvr::grasp {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Cone PlaneCone(double angle_deg, double half_deg) {
  Cone c;
  c.axis_hand = Eigen::Vector3d(std::cos(angle_deg * kDeg), std::sin(angle_deg * kDeg), 0.0);
  c.half_angle_rad = half_deg * kDeg;
  return c;
}

Cone AxisCone(const Eigen::Vector3d& axis, double half_deg, bool line) {
  Cone c;
  c.axis_hand = axis.normalized();
  c.half_angle_rad = half_deg * kDeg;
  c.line = line;
  return c;
}

bool Inside(const Cone& cone, const Eigen::Vector3d& n) {
  double cosine = std::clamp(cone.axis_hand.dot(n), -1.0, 1.0);
  if (cone.line) cosine = std::abs(cosine);
  return std::acos(cosine) <= cone.half_angle_rad;
}

int LabelFrom(const Json& v, const std::string& where, const Taxonomy& taxonomy) {
  if (!v.is_number_integer())
    Fail("{}: a grasp label of the taxonomy ({})", where, taxonomy.List(4));
  const int label = v.get<int>();
  if (!taxonomy.Find(label)) {
    Fail("{}: grasp label {} is not in taxonomy '{}' ({})", where, label, taxonomy.name,
         taxonomy.List(4));
  }
  return label;
}

}  // namespace

std::string HeuristicConfig::Check(const Taxonomy& taxonomy) const {
  const int classes = static_cast<int>(taxonomy.classes.size());
  if (rank_window < 2 || rank_window > std::max(2, classes)) {
    return fmt::format("rank_window must be 2..{}", std::max(2, classes));
  }
  for (size_t i = 0; i < rules.size(); ++i) {
    const auto& r = rules[i];
    if (!taxonomy.Find(r.first) || !taxonomy.Find(r.second) || r.first == r.second) {
      return fmt::format("rule {}: the pair must be two different labels of taxonomy '{}'", i + 1,
                         taxonomy.name);
    }
    if (r.kind == HeuristicRule::Kind::kContactCount && r.min_contacts_exclusive < 0) {
      return fmt::format("rule {}: threshold must be >= 0", i + 1);
    }
    if (r.kind == HeuristicRule::Kind::kContactNormals) {
      if (!(r.min_score_margin >= 0.0 && r.min_score_margin < 1.0)) {
        return fmt::format("rule {}: min_score_margin must be in [0, 1)", i + 1);
      }
      for (int label : {r.first, r.second}) {
        auto it = cones.find(label);
        if (it == cones.end() || it->second.empty()) {
          return fmt::format("rule {}: grasp {} has no cones of acceptance", i + 1, label);
        }
      }
    }
  }
  for (const auto& [label, list] : cones) {
    for (const auto& c : list) {
      if (!(std::abs(c.axis_hand.norm() - 1.0) < 1e-6)) {
        return fmt::format("cones of grasp {}: axis must be a unit vector", label);
      }
      if (!(c.half_angle_rad > 0.0 && c.half_angle_rad < std::numbers::pi)) {
        return fmt::format("cones of grasp {}: half angle must be in (0, 180) degrees", label);
      }
    }
  }
  return {};
}

HeuristicConfig DefaultHeuristics() {
  HeuristicConfig c;
  using K = HeuristicRule::Kind;
  c.rules = {{K::kContactCount, 3, 8, 10, 0.0},
             {K::kContactCount, 3, 6, 10, 0.0},
             {K::kContactCount, 3, 2, 5, 0.0},
             {K::kContactNormals, 5, 2, 0, 0.1},
             {K::kContactNormals, 7, 10, 0, 0.1}};
  // Lateral pinch: side opposition, thumb pad against the radial side of the index (y axis).
  c.cones[2] = {AxisCone({0, 1, 0}, 35, true)};
  // Medium wrap: palm opposition (axis normal to the palm) with the proximal phalanges
  // pressing on the far side of the object (+x).
  c.cones[5] = {AxisCone({0, 0, 1}, 50, true), AxisCone({1, 0, 0}, 35, false)};
  // Tripod: pad opposition with three virtual fingers at 120 degrees in the palm plane.
  c.cones[7] = {PlaneCone(120, 30), PlaneCone(0, 30), PlaneCone(240, 30)};
  // Thumb-2 finger: pad opposition with two virtual fingers (thumb against index + middle).
  c.cones[10] = {PlaneCone(120, 30), PlaneCone(300, 30)};
  return c;
}

HeuristicConfig HeuristicsFromJson(const Json& j, const std::string& source,
                                   const Taxonomy& taxonomy) {
  HeuristicConfig c;
  if (!j.is_object()) Fail("{}: heuristics must be a JSON object", source);
  if (j.contains("rank_window")) {
    if (!j["rank_window"].is_number_integer()) Fail("{}: 'rank_window' must be an integer", source);
    c.rank_window = j["rank_window"].get<int>();
  }
  const Json& rules = JsonRequire(j, "rules", source);
  if (!rules.is_array()) Fail("{}: 'rules' must be an array", source);
  for (size_t i = 0; i < rules.size(); ++i) {
    const Json& r = rules[i];
    const std::string where = fmt::format("{}: 'rules[{}]'", source, i);
    if (!r.is_object()) Fail("{}: must be an object", where);
    HeuristicRule rule;
    const Json& pair = JsonRequire(r, "pair", where);
    if (!pair.is_array() || pair.size() != 2) Fail("{}: 'pair' must be [first, second]", where);
    rule.first = LabelFrom(pair[0], where + " pair", taxonomy);
    rule.second = LabelFrom(pair[1], where + " pair", taxonomy);
    const Json& test = JsonRequire(r, "test", where);
    const std::string t = test.is_string() ? test.get<std::string>() : "";
    if (t == "contacts_greater_than") {
      rule.kind = HeuristicRule::Kind::kContactCount;
      const double v = JsonNumber(r, "threshold", where);
      if (v != std::floor(v) || v < 0) Fail("{}: 'threshold' must be a whole number >= 0", where);
      rule.min_contacts_exclusive = static_cast<int>(v);
    } else if (t == "contact_normals") {
      rule.kind = HeuristicRule::Kind::kContactNormals;
      if (r.contains("min_score_margin"))
        rule.min_score_margin = JsonNumber(r, "min_score_margin", where);
    } else {
      Fail("{}: 'test' must be \"contacts_greater_than\" or \"contact_normals\"", where);
    }
    c.rules.push_back(rule);
  }
  if (j.contains("cones")) {
    const Json& cones = j["cones"];
    if (!cones.is_object()) Fail("{}: 'cones' must be an object keyed by grasp label", source);
    for (const auto& [key, list] : cones.items()) {
      const int label = taxonomy.Parse(key);
      const std::string where = fmt::format("{}: 'cones.{}'", source, key);
      if (label == 0) Fail("{}: unknown grasp label", where);
      if (!list.is_array()) Fail("{}: must be an array of cones", where);
      std::vector<Cone> out;
      for (size_t i = 0; i < list.size(); ++i) {
        const std::string w = fmt::format("{}[{}]", where, i);
        const Json& a = JsonRequire(list[i], "axis", w);
        if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() ||
            !a[2].is_number()) {
          Fail("{}: 'axis' must be [x, y, z]", w);
        }
        const Eigen::Vector3d axis(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
        if (!axis.allFinite() || axis.norm() < 1e-9) Fail("{}: 'axis' must be non-zero", w);
        const double half = JsonNumber(list[i], "half_angle_deg", w);
        bool line = false;
        if (list[i].contains("line")) {
          if (!list[i]["line"].is_boolean()) Fail("{}: 'line' must be true or false", w);
          line = list[i]["line"].get<bool>();
        }
        out.push_back(AxisCone(axis, half, line));
      }
      c.cones[label] = std::move(out);
    }
  }
  if (const std::string why = c.Check(taxonomy); !why.empty()) Fail("{}: {}", source, why);
  return c;
}

HeuristicConfig ReadHeuristicsFile(const std::string& path, const Taxonomy& taxonomy) {
  return HeuristicsFromJson(ReadJsonFile(path), path, taxonomy);
}

Json HeuristicsToJson(const HeuristicConfig& config) {
  Json j;
  j["rank_window"] = config.rank_window;
  j["rules"] = Json::array();
  for (const auto& r : config.rules) {
    Json o;
    o["pair"] = {r.first, r.second};
    if (r.kind == HeuristicRule::Kind::kContactCount) {
      o["test"] = "contacts_greater_than";
      o["threshold"] = r.min_contacts_exclusive;
    } else {
      o["test"] = "contact_normals";
      o["min_score_margin"] = r.min_score_margin;
    }
    j["rules"].push_back(o);
  }
  j["cones"] = Json::object();
  for (const auto& [label, list] : config.cones) {
    Json arr = Json::array();
    for (const auto& c : list) {
      arr.push_back({{"axis", {c.axis_hand.x(), c.axis_hand.y(), c.axis_hand.z()}},
                     {"half_angle_deg", c.half_angle_rad / kDeg},
                     {"line", c.line}});
    }
    j["cones"][std::to_string(label)] = arr;
  }
  return j;
}

double ConeScore(const HeuristicConfig& config, int label,
                 const std::vector<ContactNormal>& normals) {
  auto it = config.cones.find(label);
  if (it == config.cones.end() || it->second.empty() || normals.empty()) return 0.0;
  const auto& cones = it->second;
  std::vector<bool> covered(cones.size(), false);
  int inside = 0;
  for (const auto& n : normals) {
    bool in_any = false;
    for (size_t c = 0; c < cones.size(); ++c) {
      if (Inside(cones[c], n.normal_hand)) {
        covered[c] = true;
        in_any = true;
      }
    }
    inside += in_any;
  }
  const double covered_fraction =
      static_cast<double>(std::count(covered.begin(), covered.end(), true)) /
      static_cast<double>(cones.size());
  return static_cast<double>(inside) / static_cast<double>(normals.size()) * covered_fraction;
}

HeuristicDecision ApplyHeuristics(const HeuristicConfig& config, const std::vector<int>& ranking,
                                  const Posture& posture) {
  HeuristicDecision d;
  if (ranking.empty()) return d;
  d.label = ranking.front();
  const int top = ranking.front();
  const size_t window = std::min(ranking.size(), static_cast<size_t>(config.rank_window));
  for (size_t i = 0; i < config.rules.size(); ++i) {
    const HeuristicRule& r = config.rules[i];
    if (top != r.first && top != r.second) continue;
    const int partner = top == r.first ? r.second : r.first;
    if (std::find(ranking.begin() + 1, ranking.begin() + static_cast<long>(window), partner) ==
        ranking.begin() + static_cast<long>(window)) {
      continue;
    }
    if (r.kind == HeuristicRule::Kind::kContactCount) {
      if (posture.contacts < 0) continue;
      const bool more = posture.contacts > r.min_contacts_exclusive;
      d.label = more ? r.first : r.second;
      d.reason = fmt::format("{}-{}: {} contacts {} {}", r.first, r.second, posture.contacts,
                             more ? ">" : "<=", r.min_contacts_exclusive);
    } else {
      if (posture.normals.empty()) continue;
      const double a = ConeScore(config, r.first, posture.normals);
      const double b = ConeScore(config, r.second, posture.normals);
      if (a - b > r.min_score_margin) {
        d.label = r.first;
      } else if (b - a > r.min_score_margin) {
        d.label = r.second;
      }
      d.reason = fmt::format("{}-{}: cone scores {:.2f} / {:.2f}", r.first, r.second, a, b);
    }
    d.rule = static_cast<int>(i);
    d.changed = d.label != top;
    return d;
  }
  return d;
}

}  // namespace pbdvr::grasp
