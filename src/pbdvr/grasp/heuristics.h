#pragma once
// The heuristic rules of thesis table 5.1, applied after the nearest-neighbour ranking to
// disambiguate grasps whose postures look alike:
//   3-8, 3-6: grasp 3 if #contacts > 10;  3-2: grasp 3 if #contacts > 5   (contact counts)
//   5-2, 7-10: check contact normals                                      (cones of acceptance)
// A rule fires when the nearest class and one of the next (rank_window - 1) classes are its
// pair. Every rule and threshold comes from a JSON file (datasets/grasp/heuristics.json, whose
// values equal DefaultHeuristics()).
//
// Cones of acceptance (section 5.3.1, virtual fingers): each grasp that a normals rule uses
// lists cones in the hand frame (see postures.h), each an axis and a half-angle; a "line" cone
// also accepts the opposite direction (an opposition axis). A set of contact normals fits a
// grasp with score = (fraction of normals inside any of its cones) x (fraction of its cones
// holding at least one normal): a grasp is recognised only if its opposition pattern is there
// and nothing else is. The rule picks the pair member whose score is higher by more than
// min_score_margin; otherwise the nearest-neighbour decision stands.

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/core/json.h"
#include "pbdvr/grasp/postures.h"

namespace pbdvr::grasp {

struct Cone {
  Eigen::Vector3d axis_hand = Eigen::Vector3d::UnitZ();  // unit
  double half_angle_rad = 0.5;
  bool line = false;  // also accept -axis
};

struct HeuristicRule {
  enum class Kind { kContactCount, kContactNormals };
  Kind kind = Kind::kContactCount;
  int first = 0;   // the grasp chosen when the test passes (3 in "grasp 3 if #contacts > 10")
  int second = 0;  // the other grasp of the pair
  int min_contacts_exclusive = 10;  // kContactCount: first if contacts > this, else second
  double min_score_margin = 0.1;    // kContactNormals: score difference needed to decide
};

struct HeuristicConfig {
  int rank_window = 2;  // a rule fires when its pair is the nearest class and one of the next
  std::vector<HeuristicRule> rules;
  std::map<int, std::vector<Cone>> cones;  // grasp label -> cones of acceptance
  // Empty when valid; labels must be classes of `taxonomy`.
  std::string Check(const Taxonomy& taxonomy = ThesisTaxonomy()) const;
};

// Table 5.1 with this project's cones (datasets/grasp/heuristics.json documents them).
HeuristicConfig DefaultHeuristics();
HeuristicConfig HeuristicsFromJson(const Json& j, const std::string& source,
                                   const Taxonomy& taxonomy = ThesisTaxonomy());
HeuristicConfig ReadHeuristicsFile(const std::string& path,
                                   const Taxonomy& taxonomy = ThesisTaxonomy());
Json HeuristicsToJson(const HeuristicConfig& config);

// Score in [0, 1] of `normals` against grasp `label`'s cones (0 without normals or cones).
double ConeScore(const HeuristicConfig& config, int label,
                 const std::vector<ContactNormal>& normals);

struct HeuristicDecision {
  int label = 0;         // the final decision
  int rule = -1;         // index of the rule that fired (-1: none)
  bool changed = false;  // the rule changed the nearest-neighbour decision
  std::string reason;    // "3-8: 12 contacts > 10", empty when no rule fired
};

// Applies the first rule whose pair matches `ranking` (labels, nearest first) and whose data
// are present (a count rule needs contacts >= 0, a normals rule needs normals).
HeuristicDecision ApplyHeuristics(const HeuristicConfig& config, const std::vector<int>& ranking,
                                  const Posture& posture);

}  // namespace pbdvr::grasp
