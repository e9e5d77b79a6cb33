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
#include "pbdvr/core/progress.h"
#include "pbdvr/grasp/taxonomy_file.h"

namespace pbdvr::grasp {

JointAngles MeanJointVariance(const std::vector<Posture>& postures) {
  std::map<std::string, std::vector<const Posture*>> by_subject;
  for (const auto& p : postures) by_subject[p.subject].push_back(&p);
  JointAngles mean{};
  int subjects = 0;
  for (const auto& [subject, list] : by_subject) {
    if (list.size() < 2) continue;  // a variance needs two samples
    ++subjects;
    for (int j = 0; j < kNumJointSlots; ++j) {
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
  if (ToString(patterns).empty()) return "grasp.patterns must be mean or all";
  return {};
}

void GraspTrainOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "features", &features, "joints used: auto (variance analysis), all, or a comma list");
  r.Add(s, "min_joint_sd_rad", &min_joint_sd_rad,
        "auto features: drop joints whose across-trial SD is below this (rad)");
  r.AddEnum(s, "patterns", &patterns, kPatternKindNames,
            "one mean pattern per grasp, or every training posture");
  r.Add(s, "train_subject", &subject, "train on this subject's postures only (empty: all)");
  r.Add(s, "taxonomy", &taxonomy_file,
        "grasp taxonomy JSON (datasets/taxonomies/; empty: the thesis's eleven grasps)");
}

namespace {

std::vector<int> SelectJoints(const GraspTrainOptions& o, const JointAngles& variance,
                              JointMask available, const std::string& source) {
  std::vector<int> joints;
  if (o.features == "all") {
    for (int j = 0; j < kNumJointSlots; ++j) {
      if (HasJoint(available, j)) joints.push_back(j);
    }
  } else if (o.features == "auto") {
    for (int j = 0; j < kNumJointSlots; ++j) {
      if (!HasJoint(available, j)) continue;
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
      if (!HasJoint(available, j)) {
        Fail("features: {} has no joint '{}' ({} glove data)", source, name, LayoutName(available));
      }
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
  if (const std::string why = options.Check(); !why.empty()) throw Error(why);
  std::vector<Posture> used;
  for (const auto& p : training.postures) {
    if (options.subject.empty() || p.subject == options.subject) used.push_back(p);
  }
  if (used.empty()) Fail("{}: no postures of subject '{}'", training.source, options.subject);
  std::map<int, int> count;  // label -> training postures
  for (const auto& p : used) {
    if (!training.taxonomy.Find(p.label)) {
      FailAt(training.source, p.source_line, "label",
             "training postures need a grasp label of the taxonomy");
    }
    ++count[p.label];
  }
  GraspTrainResult result;
  GraspModel& m = result.model;
  m.taxonomy = training.taxonomy;
  m.available = training.joints;
  for (const auto& [label, n] : count) m.classes.push_back(label);
  const bool need_variance = options.features == "auto";
  if (need_variance || used.size() >= 2) {
    try {
      m.joint_variance_rad2 = MeanJointVariance(used);
    } catch (const Error&) {
      if (need_variance) throw;
    }
  }
  m.joints = SelectJoints(options, m.joint_variance_rad2, m.available, training.source);
  m.patterns_kind = ToString(options.patterns);
  m.training_postures = static_cast<int>(used.size());
  std::set<std::string> subjects;
  for (const auto& p : used) subjects.insert(p.subject);
  m.subjects.assign(subjects.begin(), subjects.end());
  if (options.patterns == PatternKind::kAll) {
    for (const auto& p : used) m.patterns.push_back({p.label, Project(m.joints, p)});
  } else {
    for (int c : m.classes) {
      GraspPattern pat{c, std::vector<double>(m.joints.size(), 0.0)};
      for (const auto& p : used) {
        if (p.label != c) continue;
        const auto f = Project(m.joints, p);
        for (size_t i = 0; i < f.size(); ++i) pat.features_rad[i] += f[i];
      }
      for (double& v : pat.features_rad) v /= count[c];
      m.patterns.push_back(std::move(pat));
    }
  }
  std::vector<std::string> dropped;
  for (int j = 0; j < kNumJointSlots; ++j) {
    if (!HasJoint(m.available, j)) continue;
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
  if (m.classes.size() != m.taxonomy.classes.size() || !m.taxonomy.IsThesis()) {
    result.summary += fmt::format("; {} of the {} classes of taxonomy '{}'", m.classes.size(),
                                  m.taxonomy.classes.size(), m.taxonomy.name);
  }
  return result;
}

Json GraspModelToJson(const GraspModel& m) {
  Json j;
  j["format"] = "pbdvr grasp model";
  j["version"] = 1;
  if (!m.taxonomy.IsThesis()) j["taxonomy"] = TaxonomyClassesToJson(m.taxonomy);
  j["classes"] = m.classes;
  j["joints"] = Json::array();
  for (int idx : m.joints)
    j["joints"].push_back(std::string(JointNames()[static_cast<size_t>(idx)]));
  j["joint_variance_rad2"] = Json::object();
  for (int idx = 0; idx < kNumJointSlots; ++idx) {
    if (!HasJoint(m.available, idx)) continue;
    j["joint_variance_rad2"][std::string(JointNames()[static_cast<size_t>(idx)])] =
        m.joint_variance_rad2[static_cast<size_t>(idx)];
  }
  j["patterns_kind"] = m.patterns_kind;
  j["subjects"] = m.subjects;
  j["training_postures"] = m.training_postures;
  j["patterns"] = Json::array();
  for (const auto& p : m.patterns) {
    j["patterns"].push_back({{"label", p.label},
                             {"name", m.taxonomy.Get(p.label).name},
                             {"angles_rad", p.features_rad}});
  }
  return j;
}

namespace {

std::vector<int> ModelClassesFromJson(const Json& j, const GraspModel& m,
                                      const std::string& source) {
  std::set<int> from_patterns;
  for (const auto& p : m.patterns) from_patterns.insert(p.label);
  if (!j.contains("classes")) return {from_patterns.begin(), from_patterns.end()};
  const Json& classes = j["classes"];
  if (!classes.is_array() || classes.empty()) {
    Fail("{}: 'classes' must be a non-empty array of labels", source);
  }
  std::set<int> listed;
  for (const auto& c : classes) {
    if (!c.is_number_integer() || !m.taxonomy.Find(c.get<int>())) {
      Fail("{}: 'classes': {} is not a label of taxonomy '{}'", source, c.dump(), m.taxonomy.name);
    }
    listed.insert(c.get<int>());
  }
  for (int c : listed) {
    if (!from_patterns.count(c)) {
      Fail("{}: no pattern for grasp class {} {}", source, c, m.taxonomy.Get(c).name);
    }
  }
  for (int c : from_patterns) {
    if (!listed.count(c)) Fail("{}: pattern of class {} not listed in 'classes'", source, c);
  }
  return {listed.begin(), listed.end()};
}

}  // namespace

GraspModel GraspModelFromJson(const Json& j, const std::string& source) {
  GraspModel m;
  if (!j.is_object() || j.value("format", "") != "pbdvr grasp model") {
    Fail("{}: not a pbdvr grasp model (expected \"format\": \"pbdvr grasp model\")", source);
  }
  if (j.contains("taxonomy")) {
    m.taxonomy = TaxonomyClassesFromJson(j["taxonomy"], source + ": 'taxonomy'");
    m.taxonomy.source = source;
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
  m.available = 0;
  for (int idx : m.joints) m.available |= JointMask{1} << idx;
  if (j.contains("joint_variance_rad2") && j["joint_variance_rad2"].is_object()) {
    for (const auto& [name, v] : j["joint_variance_rad2"].items()) {
      const int idx = JointIndex(name);
      if (idx >= 0 && v.is_number()) {
        m.joint_variance_rad2[static_cast<size_t>(idx)] = v.get<double>();
        m.available |= JointMask{1} << idx;
      }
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
  if (!patterns.is_array() || patterns.empty()) {
    Fail("{}: 'patterns' must be a non-empty array", source);
  }
  for (size_t i = 0; i < patterns.size(); ++i) {
    const std::string where = fmt::format("{}: 'patterns[{}]'", source, i);
    const Json& p = patterns[i];
    const Json& label = JsonRequire(p, "label", where);
    if (!label.is_number_integer() || !m.taxonomy.Find(label.get<int>())) {
      Fail("{}: 'label' must be a label of taxonomy '{}' ({})", where, m.taxonomy.name,
           m.taxonomy.List(4));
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
    m.patterns.push_back(std::move(pat));
  }
  m.classes = ModelClassesFromJson(j, m, source);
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
  std::map<int, double> best;  // label -> squared distance to its nearest pattern
  for (const auto& pat : model.patterns) {
    double d2 = 0.0;
    for (size_t i = 0; i < model.joints.size(); ++i) {
      const double d =
          posture.angles_rad[static_cast<size_t>(model.joints[i])] - pat.features_rad[i];
      d2 += d * d;
    }
    auto [it, fresh] = best.emplace(pat.label, d2);
    if (!fresh) it->second = std::min(it->second, d2);
  }
  Classification c;
  for (const auto& [label, d2] : best) c.ranking.push_back(label);  // ascending labels
  // Ties go to the lower label so that the result never depends on pattern order.
  std::stable_sort(c.ranking.begin(), c.ranking.end(),
                   [&](int a, int b) { return best.at(a) < best.at(b); });
  for (int label : c.ranking) c.distances.push_back(std::sqrt(best.at(label)));
  c.nearest = c.ranking.front();
  c.predicted = c.nearest;
  if (heuristics) {
    c.heuristic = ApplyHeuristics(*heuristics, c.ranking, posture);
    c.predicted = c.heuristic.label;
  }
  return c;
}

namespace {

// The rules that need data no test posture has: skipped, with one warning per kind.
void WarnAboutUnusableRules(const HeuristicConfig& config, const PostureSet& test) {
  bool counts = false, normals = false;
  for (const auto& p : test.postures) {
    counts |= p.contacts >= 0;
    normals |= !p.normals.empty();
  }
  std::string no_counts, no_normals;
  for (const auto& r : config.rules) {
    const bool is_count = r.kind == HeuristicRule::Kind::kContactCount;
    if (is_count ? counts : normals) continue;
    std::string& list = is_count ? no_counts : no_normals;
    list += fmt::format("{}{}-{}", list.empty() ? "" : ", ", r.first, r.second);
  }
  if (!no_counts.empty()) {
    Warn(fmt::format("{}: no contact counts known: heuristic rule(s) {} skipped", test.source,
                     no_counts));
  }
  if (!no_normals.empty()) {
    Warn(fmt::format("{}: no contact normals known: heuristic rule(s) {} skipped", test.source,
                     no_normals));
  }
}

void CheckTestSet(const GraspModel& model, const PostureSet& test) {
  JointMask need = 0;
  for (int j : model.joints) need |= JointMask{1} << j;
  if ((test.joints & need) != need) {
    Fail("{}: the model needs joint(s) {} that the data lack ({} glove data)", test.source,
         JointList(need & ~test.joints), LayoutName(test.joints));
  }
  if (!test.taxonomy.SameClasses(model.taxonomy)) {
    Fail(
        "{}: labels of taxonomy '{}' but the model's are of taxonomy '{}' (give the model's "
        "--grasp.taxonomy)",
        test.source, test.taxonomy.name, model.taxonomy.name);
  }
}

}  // namespace

GraspClassifyResult ClassifyPostures(const GraspClassifyOptions& options, const GraspModel& model,
                                     const PostureSet& test,
                                     const HeuristicConfig* taxonomy_rules) {
  if (const std::string why = options.Check(); !why.empty()) throw Error(why);
  CheckTestSet(model, test);
  HeuristicConfig config;
  config.rules.clear();
  if (options.use_heuristics) {
    if (!options.heuristics_file.empty()) {
      config = ReadHeuristicsFile(options.heuristics_file, model.taxonomy);
    } else if (taxonomy_rules) {
      config = *taxonomy_rules;
    } else if (model.taxonomy.IsThesis()) {
      config = DefaultHeuristics();
    }
    WarnAboutUnusableRules(config, test);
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

std::string_view ToString(GraspTrainResult::Status status) {
  switch (status) {
    case GraspTrainResult::Status::kOk:
      return "ok";
  }
  return {};
}

std::string_view ToString(GraspClassifyResult::Status status) {
  switch (status) {
    case GraspClassifyResult::Status::kOk:
      return "ok";
  }
  return {};
}

}  // namespace pbdvr::grasp
