#pragma once
// Grasp taxonomy files (datasets/README.md, "Grasp taxonomy files"; datasets/taxonomies/):
//   {"format": "pbdvr grasp taxonomy", "name": "...", "description": "...",
//    "classes": [{"label": 1, "name": "hook", "title": "Hook", "type": "power"}, ...],
//    "heuristics": {...}}   // optional: the rules and cones of datasets/grasp/heuristics.json
// label: a positive integer id; name: snake_case ([a-z0-9_], not only digits), unique; type:
// power, precision or intermediate. The thesis taxonomy (ThesisTaxonomy()) is the default.

#include <string>

#include "pbdvr/core/json.h"
#include "pbdvr/grasp/heuristics.h"
#include "pbdvr/grasp/taxonomy.h"

namespace pbdvr::grasp {

struct TaxonomyFile {
  Taxonomy taxonomy;
  bool has_heuristics = false;
  HeuristicConfig heuristics;  // when has_heuristics
};

TaxonomyFile TaxonomyFromJson(const Json& j, const std::string& source);
// An empty path gives the thesis taxonomy with the table 5.1 heuristics.
TaxonomyFile LoadTaxonomy(const std::string& path);

// The classes only ("name" and "classes"), as models embed them.
Json TaxonomyClassesToJson(const Taxonomy& taxonomy);
Taxonomy TaxonomyClassesFromJson(const Json& j, const std::string& source);

}  // namespace pbdvr::grasp
