#include "pbdvr/report/experiments.h"

#include <filesystem>
#include <sstream>

#include <toml++/toml.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::report {
namespace {

// The step of `root`'s [experiment] steps containing `step`.
std::string FindStep(const toml::table& root, const std::string& path, const std::string& step) {
  const toml::array* steps = root["experiment"]["steps"].as_array();
  if (!steps) Fail("{}: no [experiment] steps", path);
  std::string found;
  int count = 0;
  for (const auto& node : *steps) {
    const auto* text = node.as_string();
    if (!text || text->get().find(step) == std::string::npos) continue;
    ++count;
    found = text->get();
  }
  if (count != 1) Fail("{}: {} steps contain '{}' (the report needs one)", path, count, step);
  return found;
}

// Whether `flag` (`section.key`) names a key in one of the sections `registry` has.
bool InSectionOf(const OptionRegistry& registry, const std::string& flag) {
  const size_t dot = flag.find('.');
  if (dot == std::string::npos) return false;
  const std::string_view section(flag.data(), dot + 1);
  for (const auto& f : registry.fields()) {
    if (f.key.starts_with(section)) return true;
  }
  return false;
}

}  // namespace

void ApplyStepFlags(OptionRegistry& registry, const std::string& step, const std::string& source) {
  std::vector<std::string> words;
  std::istringstream in(step);
  for (std::string w; in >> w;) words.push_back(w);
  for (size_t i = 0; i < words.size(); ++i) {
    if (words[i].rfind("--", 0) != 0) continue;
    const std::string flag = words[i].substr(2);
    // A key of one of the registry's sections, known or not: Set names an old or misspelt key,
    // as the step's command would, instead of the report silently running without it.
    if (registry.Find(flag) || InSectionOf(registry, flag)) {
      if (i + 1 == words.size()) Fail("{}: {} has no value", source, words[i]);
      registry.Set(flag, words[++i], source);
      continue;
    }
    // A short flag of one of the registry's keys (`--control-points` for nurbs.control_points).
    std::string name = flag;
    for (char& c : name) c = c == '-' ? '_' : c;
    for (const auto& f : registry.fields()) {
      if (f.key.substr(f.key.find('.') + 1) == name) {
        Fail("{}: write --{} instead of {} so that the thesis report reads it too", source, f.key,
             words[i]);
      }
    }
  }
}

std::string RepositoryFile(const std::string& relative) {
  const std::string path = std::string(PBDVR_SOURCE_DIR) + "/" + relative;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    Fail("{} not found (the thesis report reads it from the repository checkout {})", relative,
         PBDVR_SOURCE_DIR);
  }
  return path;
}

void ApplyExperiment(OptionRegistry& registry, const std::string& name, const std::string& step) {
  const std::string path = RepositoryFile("experiments/" + name + ".toml");
  registry.ApplyTomlFile(path);
  if (step.empty()) return;
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    Fail("{}:{}: not valid TOML: {}", path, e.source().begin.line, e.description());
  }
  ApplyStepFlags(registry, FindStep(root, path, step), path + " step '" + step + "'");
}

nurbs::DemoFitOptions ExperimentFit(const std::string& name, const std::string& step) {
  nurbs::DemoFitOptions options;
  OptionRegistry registry;
  options.Describe(registry, "nurbs");
  ApplyExperiment(registry, name, step);
  if (const std::string why = options.Check(); !why.empty()) Fail("{}: {}", name, why);
  return options;
}

traj::LearnOptions ExperimentLearn(const std::string& name, const std::string& step) {
  traj::LearnOptions options;
  OptionRegistry registry;
  options.Describe(registry);
  ApplyExperiment(registry, name, step);
  if (const std::string why = options.Check(); !why.empty()) Fail("{}: {}", name, why);
  return options;
}

scene::Scene RepositoryScene(const std::string& name) {
  return scene::ReadScene(RepositoryFile("datasets/scenes/" + name + ".json"));
}

}  // namespace pbdvr::report
