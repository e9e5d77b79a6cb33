#pragma once
// Grasp classification of thesis section 5.3.1: joint selection by variance analysis (figure
// 5.3), nearest-neighbour ranking of the grasp patterns in joint space (Euclidean distance over
// the selected joints), then the heuristic rules of table 5.1 (heuristics.h).

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/core/json.h"
#include "pbdvr/grasp/heuristics.h"
#include "pbdvr/grasp/postures.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::grasp {

// Figure 5.3: for each subject, the variance of every joint over all of that subject's
// postures (all grasps pooled); then the mean over subjects. rad^2, by joint slot.
JointAngles MeanJointVariance(const std::vector<Posture>& postures);

// What a trained model keeps per grasp (GraspTrainOptions::patterns).
enum class PatternKind { kMean, kAll };
inline constexpr EnumName<PatternKind> kPatternKindNames[] = {{PatternKind::kMean, "mean"},
                                                              {PatternKind::kAll, "all"}};
// The kind's option name ("mean", "all"), also GraspModel::patterns_kind; empty for a value
// outside the enum.
inline std::string_view ToString(PatternKind k) { return NameOf(k, kPatternKindNames); }

struct GraspTrainOptions {
  // Joints used: "auto" (variance analysis), "all", or a comma list of joint names.
  std::string features = "auto";
  // auto: drop joints whose standard deviation (sqrt of the mean variance) is below this. The
  // thesis writes "variance lower than 0.1 rad"; only a standard deviation has that unit.
  double min_joint_sd_rad = 0.1;
  // "mean": one pattern per grasp (the mean training posture, as the thesis's 11 patterns);
  // "all": every training posture is a pattern (the ranking uses each class's nearest one).
  PatternKind patterns = PatternKind::kMean;
  std::string subject;  // train on this subject's postures only (empty: all)
  // Taxonomy JSON file of the labels (empty: the thesis's eleven grasps). Read by the CLI into
  // PostureSet::taxonomy; training uses the taxonomy of the set it is given.
  std::string taxonomy_file;
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct GraspPattern {
  int label = 0;
  std::vector<double> features_rad;  // selected joints, in GraspModel::joints order
};

struct GraspModel {
  Taxonomy taxonomy = ThesisTaxonomy();  // what the labels mean
  std::vector<int> classes;              // the labels trained (ascending): predictions are these
  JointMask available = kJoints22;       // joints the training data held
  std::vector<int> joints;               // selected joint slots, ascending
  JointAngles joint_variance_rad2{};     // figure 5.3 values of the training data
  std::vector<GraspPattern> patterns;
  std::string patterns_kind = "mean";  // ToString(PatternKind) (text: read back from JSON)
  std::vector<std::string> subjects;   // whose postures trained it
  int training_postures = 0;
};

struct GraspTrainResult {
  enum class Status { kOk };
  Status status = Status::kOk;
  GraspModel model;
  std::string message;
  std::string summary;  // one line
};
// The status as a name in lower snake case (e.g. "ok"); empty for a value outside the enum.
std::string_view ToString(GraspTrainResult::Status status);

// Trains the classes that have training postures (any subset of the taxonomy). Throws
// pbdvr::Error when a feature name is unknown or missing from the data, or no posture matches
// the subject filter.
GraspTrainResult TrainGraspModel(const GraspTrainOptions& options, const PostureSet& training);

Json GraspModelToJson(const GraspModel& model);
GraspModel GraspModelFromJson(const Json& j, const std::string& source);

struct GraspClassifyOptions {
  bool use_heuristics = true;    // apply the table 5.1 rules after the nearest-neighbour ranking
  std::string heuristics_file;   // JSON rules and cones (empty: the built-in table 5.1)
  std::string subjects;          // classify only these subjects' postures (comma list; empty: all)
  std::string exclude_subjects;  // and never these (comma list)
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct Classification {
  std::vector<int> ranking;       // labels, nearest first
  std::vector<double> distances;  // distance of each ranked label
  int nearest = 0;                // ranking.front()
  int predicted = 0;              // after the heuristics
  HeuristicDecision heuristic;    // which rule fired, if any
};

// Ranks the model's classes for one posture and applies the heuristics (when given). The
// posture must hold the model's joints (ClassifyPostures checks the set).
Classification ClassifyPosture(const GraspModel& model, const Posture& posture,
                               const HeuristicConfig* heuristics);

struct Prediction {
  std::string subject;
  int trial = 0;
  int label = 0;
  int predicted = 0;
};

struct GraspClassifyResult {
  enum class Status { kOk };
  Status status = Status::kOk;
  std::vector<Prediction> predictions;
  std::vector<Classification> details;
  int heuristic_changes = 0;  // decisions the rules changed
  std::string message;
  std::string summary;
};
// The status as a name in lower snake case (e.g. "ok"); empty for a value outside the enum.
std::string_view ToString(GraspClassifyResult::Status status);

// The rules: options.heuristics_file, else `taxonomy_rules` (a taxonomy file's), else table
// 5.1 for the thesis taxonomy (none for another). Rules that need contact counts or normals
// are skipped with a warning when no test posture has them. Throws when the test set lacks a
// joint the model needs (naming it) or uses another taxonomy.
GraspClassifyResult ClassifyPostures(const GraspClassifyOptions& options, const GraspModel& model,
                                     const PostureSet& test,
                                     const HeuristicConfig* taxonomy_rules = nullptr);

}  // namespace pbdvr::grasp
