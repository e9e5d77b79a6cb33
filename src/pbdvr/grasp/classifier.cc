#include "pbdvr/grasp/classifier.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::grasp {

std::array<double, kNumJoints> MeanJointVariance(const std::vector<Posture>& postures) {
  std::map<std::string, std::vector<const Posture*>> by_subject;
  for (const auto& p : postures) by_subject[p.subject].push_back(&p);
  std::array<double, kNumJoints> mean{};
  int subjects = 0;
  for (const auto& [subject, list] : by_subject) {
    if (list.size() < 2) continue;  // a variance needs two samples
    ++subjects;
    for (int j = 0; j < kNumJoints; ++j) {
      double m = 0.0;
      for (const Posture* p : list) m += p->angles_rad[static_cast<size_t>(j)];
      m /= static_cast<double>(list.size());
      double v = 0.0;
      for (const Posture* p : list) {
        const double d = p->angles_rad[static_cast<size_t>(j)] - m;
        v += d * d;
      }
      mean[static_cast<size_t>(j)] += v / static_cast<double>(list.size() - 1);
    }
  }
  if (subjects == 0) Fail("variance analysis needs a subject with at least two postures");
  for (double& v : mean) v /= subjects;
  return mean;
}

std::string GraspTrainOptions::Check() const {
  if (features.empty()) return "grasp.features must be auto, all or a comma list of joints";
  if (!(min_joint_sd_rad >= 0.0)) return "grasp.min_joint_sd_rad must be >= 0";
  if (patterns != "mean" && patterns != "all") return "grasp.patterns must be mean or all";
  return {};
}

void GraspTrainOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "features", &features, "joints used: auto (variance analysis), all, or a comma list");
  r.Add(s, "min_joint_sd_rad", &min_joint_sd_rad,
        "auto features: drop joints whose across-trial SD is below this (rad)");
  r.AddChoice(s, "patterns", &patterns, {"mean", "all"},
              "one mean pattern per grasp, or every training posture");
  r.Add(s, "train_subject", &subject, "train on this subject's postures only (empty: all)");
}

namespace {

std::vector<int> SelectJoints(const GraspTrainOptions& o,
                              const std::array<double, kNumJoints>& variance) {
  std::vector<int> joints;
  if (o.features == "all") {
    joints.resize(kNumJoints);
    std::iota(joints.begin(), joints.end(), 0);
  } else if (o.features == "auto") {
    for (int j = 0; j < kNumJoints; ++j) {
      if (std::sqrt(variance[static_cast<size_t>(j)]) >= o.min_joint_sd_rad) joints.push_back(j);
    }
    if (joints.empty()) Fail("variance analysis dropped every joint (min_joint_sd_rad too high)");
  } else {
    std::set<int> chosen;
    size_t start = 0;
    while (start <= o.features.size()) {
      size_t end = o.features.find(',', start);
      if (end == std::string::npos) end = o.features.size();
      std::string name = o.features.substr(start, end - start);
      name.erase(0, name.find_first_not_of(" \t"));
      name.erase(name.find_last_not_of(" \t") + 1);
      const int j = JointIndex(name);
      if (j < 0)
        Fail("features: unknown joint '{}' (joint names as in the postures CSV header)", name);
      chosen.insert(j);
      start = end + 1;
    }
    joints.assign(chosen.begin(), chosen.end());
  }
  return joints;
}

std::vector<double> Project(const std::vector<int>& joints, const Posture& p) {
  std::vector<double> f;
  f.reserve(joints.size());
  for (int j : joints) f.push_back(p.angles_rad[static_cast<size_t>(j)]);
  return f;
}

}  // namespace

GraspTrainResult TrainGraspModel(const GraspTrainOptions& options, const PostureSet& training) {
  if (const std::string why = options.Check(); !why.empty()) throw UsageError(why);
  std::vector<Posture> used;
  for (const auto& p : training.postures) {
    if (options.subject.empty() || p.subject == options.subject) used.push_back(p);
  }
  if (used.empty()) Fail("{}: no postures of subject '{}'", training.source, options.subject);
  std::array<int, kNumGrasps + 1> count{};
  for (const auto& p : used) {
    if (p.label < 1 || p.label > kNumGrasps) {
      FailAt(training.source, p.source_line, "label", "training postures need a grasp label");
    }
    ++count[static_cast<size_t>(p.label)];
  }
  std::string missing;
  for (int c = 1; c <= kNumGrasps; ++c) {
    if (count[static_cast<size_t>(c)] == 0) {
      missing += (missing.empty() ? "" : ", ") + fmt::format("{} {}", c, Grasp(c).name);
    }
  }
  if (!missing.empty()) {
    Fail("{}: no training posture for grasp class(es) {}", training.source, missing);
  }
  GraspTrainResult result;
  GraspModel& m = result.model;
  const bool need_variance = options.features == "auto";
  if (need_variance || used.size() >= 2) {
    try {
      m.joint_variance_rad2 = MeanJointVariance(used);
    } catch (const Error&) {
      if (need_variance) throw;
    }
  }
  m.joints = SelectJoints(options, m.joint_variance_rad2);
  m.patterns_kind = options.patterns;
  m.training_postures = static_cast<int>(used.size());
  std::set<std::string> subjects;
  for (const auto& p : used) subjects.insert(p.subject);
  m.subjects.assign(subjects.begin(), subjects.end());
  if (options.patterns == "all") {
    for (const auto& p : used) m.patterns.push_back({p.label, Project(m.joints, p)});
  } else {
    for (int c = 1; c <= kNumGrasps; ++c) {
      GraspPattern pat{c, std::vector<double>(m.joints.size(), 0.0)};
      for (const auto& p : used) {
        if (p.label != c) continue;
        const auto f = Project(m.joints, p);
        for (size_t i = 0; i < f.size(); ++i) pat.features_rad[i] += f[i];
      }
      for (double& v : pat.features_rad) v /= count[static_cast<size_t>(c)];
      m.patterns.push_back(std::move(pat));
    }
  }
  std::vector<std::string> dropped;
  for (int j = 0; j < kNumJoints; ++j) {
    if (!std::binary_search(m.joints.begin(), m.joints.end(), j)) {
      dropped.emplace_back(JointNames()[static_cast<size_t>(j)]);
    }
  }
  std::string dropped_text;
  for (const auto& d : dropped) dropped_text += (dropped_text.empty() ? "" : ", ") + d;
  result.message = dropped.empty() ? "no joint dropped" : "dropped: " + dropped_text;
  result.summary = fmt::format(
      "trained {} patterns from {} postures of {} subject(s), {} joints ({})", m.patterns.size(),
      used.size(), m.subjects.size(), m.joints.size(), result.message);
  return result;
}

Json GraspModelToJson(const GraspModel& m) {
  Json j;
  j["format"] = "pbdvr grasp model";
  j["version"] = 1;
  j["joints"] = Json::array();
  for (int idx : m.joints)
    j["joints"].push_back(std::string(JointNames()[static_cast<size_t>(idx)]));
  j["joint_variance_rad2"] = Json::object();
  for (int idx = 0; idx < kNumJoints; ++idx) {
    j["joint_variance_rad2"][std::string(JointNames()[static_cast<size_t>(idx)])] =
        m.joint_variance_rad2[static_cast<size_t>(idx)];
  }
  j["patterns_kind"] = m.patterns_kind;
  j["subjects"] = m.subjects;
  j["training_postures"] = m.training_postures;
  j["patterns"] = Json::array();
  for (const auto& p : m.patterns) {
    j["patterns"].push_back({{"label", p.label},
                             {"name", std::string(Grasp(p.label).name)},
                             {"angles_rad", p.features_rad}});
  }
  return j;
}

GraspModel GraspModelFromJson(const Json& j, const std::string& source) {
  GraspModel m;
  if (!j.is_object() || j.value("format", "") != "pbdvr grasp model") {
    Fail("{}: not a pbdvr grasp model (expected \"format\": \"pbdvr grasp model\")", source);
  }
  const Json& joints = JsonRequire(j, "joints", source);
  if (!joints.is_array() || joints.empty()) Fail("{}: 'joints' must be a non-empty array", source);
  for (const auto& name : joints) {
    const int idx = name.is_string() ? JointIndex(name.get<std::string>()) : -1;
    if (idx < 0) Fail("{}: 'joints': unknown joint {}", source, name.dump());
    m.joints.push_back(idx);
  }
  if (!std::is_sorted(m.joints.begin(), m.joints.end()) ||
      std::adjacent_find(m.joints.begin(), m.joints.end()) != m.joints.end()) {
    Fail("{}: 'joints' must be in sensor order without repeats", source);
  }
  if (j.contains("joint_variance_rad2") && j["joint_variance_rad2"].is_object()) {
    for (const auto& [name, v] : j["joint_variance_rad2"].items()) {
      const int idx = JointIndex(name);
      if (idx >= 0 && v.is_number())
        m.joint_variance_rad2[static_cast<size_t>(idx)] = v.get<double>();
    }
  }
  m.patterns_kind = j.value("patterns_kind", "mean");
  if (j.contains("subjects") && j["subjects"].is_array()) {
    for (const auto& s : j["subjects"]) {
      if (s.is_string()) m.subjects.push_back(s.get<std::string>());
    }
  }
  m.training_postures = j.value("training_postures", 0);
  const Json& patterns = JsonRequire(j, "patterns", source);
  if (!patterns.is_array()) Fail("{}: 'patterns' must be an array", source);
  std::set<int> have;
  for (size_t i = 0; i < patterns.size(); ++i) {
    const std::string where = fmt::format("{}: 'patterns[{}]'", source, i);
    const Json& p = patterns[i];
    const Json& label = JsonRequire(p, "label", where);
    if (!label.is_number_integer() || label.get<int>() < 1 || label.get<int>() > kNumGrasps) {
      Fail("{}: 'label' must be 1..11", where);
    }
    GraspPattern pat;
    pat.label = label.get<int>();
    const Json& a = JsonRequire(p, "angles_rad", where);
    if (!a.is_array() || a.size() != m.joints.size()) {
      Fail("{}: 'angles_rad' must hold {} numbers (one per joint)", where, m.joints.size());
    }
    for (const auto& v : a) {
      if (!v.is_number() || !std::isfinite(v.get<double>())) {
        Fail("{}: 'angles_rad' must be finite numbers", where);
      }
      pat.features_rad.push_back(v.get<double>());
    }
    have.insert(pat.label);
    m.patterns.push_back(std::move(pat));
  }
  for (int c = 1; c <= kNumGrasps; ++c) {
    if (!have.count(c)) Fail("{}: no pattern for grasp class {} {}", source, c, Grasp(c).name);
  }
  return m;
}

std::string GraspClassifyOptions::Check() const { return {}; }

void GraspClassifyOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "heuristics", &use_heuristics, "apply the contact rules of table 5.1 after the ranking");
  r.Add(
      s, "heuristics_file", &heuristics_file,
      "JSON file of rules and cones (empty: built-in table 5.1, = datasets/grasp/heuristics.json)");
  r.Add(s, "test_subjects", &subjects, "classify only these subjects (comma list; empty: all)");
  r.Add(s, "exclude_subjects", &exclude_subjects, "never classify these subjects (comma list)");
}

Classification ClassifyPosture(const GraspModel& model, const Posture& posture,
                               const HeuristicConfig* heuristics) {
  std::array<double, kNumGrasps + 1> best;
  best.fill(std::numeric_limits<double>::infinity());
  for (const auto& pat : model.patterns) {
    double d2 = 0.0;
    for (size_t i = 0; i < model.joints.size(); ++i) {
      const double d =
          posture.angles_rad[static_cast<size_t>(model.joints[i])] - pat.features_rad[i];
      d2 += d * d;
    }
    double& b = best[static_cast<size_t>(pat.label)];
    b = std::min(b, d2);
  }
  Classification c;
  for (int label = 1; label <= kNumGrasps; ++label) {
    if (std::isfinite(best[static_cast<size_t>(label)])) c.ranking.push_back(label);
  }
  // Ties go to the lower label so that the result never depends on pattern order.
  std::stable_sort(c.ranking.begin(), c.ranking.end(), [&](int a, int b) {
    return best[static_cast<size_t>(a)] < best[static_cast<size_t>(b)];
  });
  for (int label : c.ranking) c.distances.push_back(std::sqrt(best[static_cast<size_t>(label)]));
  c.nearest = c.ranking.front();
  c.predicted = c.nearest;
  if (heuristics) {
    c.heuristic = ApplyHeuristics(*heuristics, c.ranking, posture);
    c.predicted = c.heuristic.label;
  }
  return c;
}

GraspClassifyResult ClassifyPostures(const GraspClassifyOptions& options, const GraspModel& model,
                                     const PostureSet& test) {
  if (const std::string why = options.Check(); !why.empty()) throw UsageError(why);
  HeuristicConfig config;
  if (options.use_heuristics) {
    config = options.heuristics_file.empty() ? DefaultHeuristics()
                                             : ReadHeuristicsFile(options.heuristics_file);
  }
  auto split = [](const std::string& list) {
    std::set<std::string> out;
    size_t start = 0;
    while (start < list.size()) {
      size_t end = list.find(',', start);
      if (end == std::string::npos) end = list.size();
      std::string item = list.substr(start, end - start);
      item.erase(0, item.find_first_not_of(" \t"));
      item.erase(item.find_last_not_of(" \t") + 1);
      if (!item.empty()) out.insert(item);
      start = end + 1;
    }
    return out;
  };
  const std::set<std::string> only = split(options.subjects),
                              never = split(options.exclude_subjects);
  GraspClassifyResult result;
  int correct = 0, labelled = 0;
  for (const auto& p : test.postures) {
    if (!only.empty() && !only.count(p.subject)) continue;
    if (never.count(p.subject)) continue;
    Classification c = ClassifyPosture(model, p, options.use_heuristics ? &config : nullptr);
    result.heuristic_changes += c.heuristic.changed;
    result.predictions.push_back({p.subject, p.trial, p.label, c.predicted});
    if (p.label > 0) {
      ++labelled;
      correct += c.predicted == p.label;
    }
    result.details.push_back(std::move(c));
  }
  if (result.predictions.empty()) {
    Fail("{}: no postures left to classify (test_subjects '{}', exclude_subjects '{}')",
         test.source, options.subjects, options.exclude_subjects);
  }
  result.summary =
      fmt::format("classified {} postures ({} heuristics, {} decisions changed by a rule)",
                  result.predictions.size(), options.use_heuristics ? "with" : "without",
                  result.heuristic_changes);
  if (labelled > 0) {
    result.summary +=
        fmt::format(", {} of {} correct ({:.1f}%)", correct, labelled, 100.0 * correct / labelled);
  }
  return result;
}

}  // namespace pbdvr::grasp
