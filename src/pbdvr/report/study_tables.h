#pragma once
// The study-wide tables of the batch workflow (workflow/Snakefile): per subject and per
// condition from the per-session outputs, and a parameter sweep's comparison of learn folders.
// `pbdvr workflow tables|compare` write them; the tallying lives here so that a script or a
// test gets the same numbers without the command line.

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/report/table.h"

namespace pbdvr::report {

// What one subject (or one condition, pooled) contributed. Sums, so that pooling is adding.
struct StudyTally {
  std::string condition;
  std::set<std::string> subjects;
  int sessions = 0;
  double duration_s = 0;
  int demos = 0;
  double demo_time_s = 0, path_m = 0;  // sums over the demonstrations
  int postures = 0, predicted = 0, recognised = 0;
  int attempts = 0, successes = 0;
  double success_time_s = 0;  // sum over successful attempts

  void Add(const StudyTally& other);
};

struct StudyTablesInput {
  std::string manifest_csv;  // the study's manifest.csv: path, subject, condition, kind
  std::string results_dir;   // results/<session stem>/{info.json, demos|postures|trials.csv}
  std::vector<std::string> prediction_csvs;  // subject,trial,label,predicted; each subject once
};

struct StudyTablesResult {
  std::map<std::string, StudyTally> subjects, conditions;
  Table by_subject, by_condition;  // CSV cells empty where nothing was measured
  std::string summary;             // "N subjects, M conditions"
};

// Reads the manifest's sessions' outputs by kind (routes: demos.csv; grasps: postures.csv;
// fixtures: trials.csv) and every session's info.json. Throws Error naming the file for a
// missing output, a subject in two conditions or a prediction for a subject not in the study.
StudyTablesResult MakeStudyTables(const StudyTablesInput& input);

// "hmm.states=5,cluster.threshold=0.03" -> {("hmm.states", "5"), ...}; throws Error for a
// name that is not KEY=VALUE[,KEY=VALUE...].
std::vector<std::pair<std::string, std::string>> ParseSweepCombination(const std::string& label);

struct SweepComparisonResult {
  std::vector<std::string> keys;  // the swept keys, in the folders' order
  Table table;                    // one row per learn folder
  std::string summary;
};

// One row per `pbdvr learn` output folder .../KEY=VALUE,.../learn (its summary.json): the
// swept values, demos, clusters, converged, trajectories, mean control points and length over
// the trajectories, largest fit error. Every folder must sweep the same keys.
SweepComparisonResult MakeSweepComparison(const std::vector<std::string>& learn_dirs);

// A table as CSV (empty cells stay empty), Markdown and LaTeX ("—" in empty cells):
// stem.csv, stem.md and stem.tex in the folder being written.
void WriteTableFiles(const AtomicDir& dir, const std::string& stem, const Table& table);

}  // namespace pbdvr::report
