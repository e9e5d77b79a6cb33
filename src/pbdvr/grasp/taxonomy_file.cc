#include "pbdvr/grasp/taxonomy_file.h"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "pbdvr/core/error.h"

namespace pbdvr::grasp {
namespace {

bool GoodName(const std::string& name) {
  if (name.empty()) return false;
  bool digits_only = true;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
    digits_only = digits_only && c >= '0' && c <= '9';
  }
  return !digits_only;  // a name of digits would read as a label
}

GraspInfo ClassFromJson(const Json& c, const std::string& where) {
  if (!c.is_object()) Fail("{}: must be an object", where);
  GraspInfo g;
  const Json& label = JsonRequire(c, "label", where);
  if (!label.is_number_integer() || label.get<int64_t>() < 1 || label.get<int64_t>() > 1'000'000) {
    Fail("{}: 'label' must be an integer 1..1000000", where);
  }
  g.label = label.get<int>();
  const Json& name = JsonRequire(c, "name", where);
  if (!name.is_string() || !GoodName(name.get<std::string>())) {
    Fail("{}: 'name' must be snake_case text (a-z, 0-9, _), not only digits", where);
  }
  g.name = name.get<std::string>();
  g.title = c.contains("title") && c["title"].is_string() ? c["title"].get<std::string>() : g.name;
  const Json& type = JsonRequire(c, "type", where);
  g.type = type.is_string() ? type.get<std::string>() : "";
  if (g.type != "power" && g.type != "precision" && g.type != "intermediate") {
    Fail("{}: 'type' must be \"power\", \"precision\" or \"intermediate\"", where);
  }
  g.power = g.type == "power";
  return g;
}

}  // namespace

Taxonomy TaxonomyClassesFromJson(const Json& j, const std::string& source) {
  if (!j.is_object()) Fail("{}: a taxonomy must be a JSON object", source);
  Taxonomy t;
  t.source = source;
  const Json& name = JsonRequire(j, "name", source);
  if (!name.is_string() || name.get<std::string>().empty()) {
    Fail("{}: 'name' must be non-empty text", source);
  }
  t.name = name.get<std::string>();
  const Json& classes = JsonRequire(j, "classes", source);
  if (!classes.is_array() || classes.empty()) {
    Fail("{}: 'classes' must be a non-empty array", source);
  }
  std::set<int> labels;
  std::set<std::string> names;
  for (size_t i = 0; i < classes.size(); ++i) {
    const std::string where = fmt::format("{}: 'classes[{}]'", source, i);
    GraspInfo g = ClassFromJson(classes[i], where);
    if (!labels.insert(g.label).second) Fail("{}: label {} appears twice", where, g.label);
    if (!names.insert(g.name).second) Fail("{}: name '{}' appears twice", where, g.name);
    t.classes.push_back(std::move(g));
  }
  std::sort(t.classes.begin(), t.classes.end(),
            [](const GraspInfo& a, const GraspInfo& b) { return a.label < b.label; });
  if (t.IsThesis()) t.name = ThesisTaxonomy().name;
  return t;
}

TaxonomyFile TaxonomyFromJson(const Json& j, const std::string& source) {
  if (!j.is_object() || j.value("format", "") != "pbdvr grasp taxonomy") {
    Fail("{}: not a grasp taxonomy (expected \"format\": \"pbdvr grasp taxonomy\")", source);
  }
  TaxonomyFile f;
  f.taxonomy = TaxonomyClassesFromJson(j, source);
  if (j.contains("heuristics")) {
    f.heuristics = HeuristicsFromJson(j["heuristics"], source + ": 'heuristics'", f.taxonomy);
    f.has_heuristics = true;
  }
  return f;
}

TaxonomyFile LoadTaxonomy(const std::string& path) {
  if (path.empty()) return {ThesisTaxonomy(), true, DefaultHeuristics()};
  return TaxonomyFromJson(ReadJsonFile(path), path);
}

Json TaxonomyClassesToJson(const Taxonomy& t) {
  Json j;
  j["name"] = t.name;
  j["classes"] = Json::array();
  for (const auto& c : t.classes) {
    j["classes"].push_back(
        {{"label", c.label}, {"name", c.name}, {"title", c.title}, {"type", c.type}});
  }
  return j;
}

}  // namespace pbdvr::grasp
