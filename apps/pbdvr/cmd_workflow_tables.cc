// `pbdvr workflow tables` (the study's per-subject and per-condition summaries) and
// `pbdvr workflow compare` (the parameter sweep's comparison table): the study-wide steps of
// workflow/Snakefile. Each writes CSV (empty cells where nothing was measured), Markdown and
// LaTeX from one table, into an output folder replaced atomically.

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/grasp/evaluation.h"
#include "pbdvr/grasp/postures.h"
#include "pbdvr/guidance/trials.h"
#include "pbdvr/report/table.h"
#include "pbdvr/session/demos.h"

namespace pbdvr::cli {
namespace {

namespace fs = std::filesystem;

// What one subject (or one condition, pooled) contributed.
struct Tally {
  std::string condition;
  std::set<std::string> subjects;
  int sessions = 0;
  double duration_s = 0;
  int demos = 0;
  double demo_time_s = 0, path_m = 0;
  int postures = 0, predicted = 0, recognised = 0;
  int attempts = 0, successes = 0;
  double success_time_s = 0;

  void Add(const Tally& o) {
    subjects.insert(o.subjects.begin(), o.subjects.end());
    sessions += o.sessions;
    duration_s += o.duration_s;
    demos += o.demos;
    demo_time_s += o.demo_time_s;
    path_m += o.path_m;
    postures += o.postures;
    predicted += o.predicted;
    recognised += o.recognised;
    attempts += o.attempts;
    successes += o.successes;
    success_time_s += o.success_time_s;
  }
};

std::string Ratio(double num, int den, int decimals) {
  return den > 0 ? report::Fixed(num / den, decimals) : "";
}

void AddDemos(const std::string& path, Tally& t) {
  for (const auto& d : session::ReadDemonstrationsCsv(path)) {
    ++t.demos;
    if (d.t_s.size() > 1) t.demo_time_s += d.t_s.back() - d.t_s.front();
    for (size_t i = 1; i < d.position_m.size(); ++i) {
      t.path_m += (d.position_m[i] - d.position_m[i - 1]).norm();
    }
  }
}

void AddTrials(const std::string& path, Tally& t) {
  for (const auto& trial : guidance::ReadTrialsCsv(path)) {
    ++t.attempts;
    if (trial.success) {
      ++t.successes;
      t.success_time_s += trial.time_s;
    }
  }
}

// One subject's tally from its sessions' outputs in `results/<session stem>/`.
std::map<std::string, Tally> TallySubjects(const std::string& manifest_path,
                                           const fs::path& results) {
  const CsvTable m = ReadCsv(manifest_path);
  const int path = m.RequireColumn("path"), subject = m.RequireColumn("subject");
  const int condition = m.RequireColumn("condition"), kind = m.RequireColumn("kind");
  std::map<std::string, Tally> out;
  for (size_t i = 0; i < m.num_rows(); ++i) {
    Tally& t = out[m.Text(i, subject)];
    t.subjects.insert(m.Text(i, subject));
    if (t.sessions > 0 && t.condition != m.Text(i, condition)) {
      m.FailAt(i, condition,
               fmt::format("subject {} is also in condition {}", m.Text(i, subject), t.condition));
    }
    t.condition = m.Text(i, condition);
    ++t.sessions;
    const fs::path dir = results / fs::path(m.Text(i, path)).stem();
    t.duration_s += JsonNumber(ReadJsonFile((dir / "info.json").string()), "duration_s",
                               (dir / "info.json").string());
    const std::string& k = m.Text(i, kind);
    if (k == "routes") AddDemos((dir / "demos.csv").string(), t);
    if (k == "grasps")
      t.postures += grasp::ReadPosturesCsv((dir / "postures.csv").string()).postures.size();
    if (k == "fixtures") AddTrials((dir / "trials.csv").string(), t);
  }
  return out;
}

std::vector<std::string> Cells(const Tally& t) {
  return {std::to_string(t.sessions),
          report::Fixed(t.duration_s, 1),
          std::to_string(t.demos),
          Ratio(t.demo_time_s, t.demos, 2),
          Ratio(t.path_m, t.demos, 3),
          std::to_string(t.postures),
          Ratio(t.recognised, t.predicted, 3),
          std::to_string(t.attempts),
          Ratio(t.successes, t.attempts, 3),
          Ratio(t.success_time_s, t.successes, 2)};
}

const std::vector<std::string> kTallyColumns = {
    "sessions",     "duration_s",       "demos",    "demo_duration_s", "path_length_m",
    "grasp_trials", "recognition_rate", "attempts", "success_rate",    "success_time_s"};

void WriteTable(AtomicDir& dir, const std::string& stem, const report::Table& csv_table) {
  report::Table shown = csv_table;
  for (auto& row : shown.rows) {
    for (auto& cell : row) {
      if (cell.empty()) cell = report::Empty();
    }
  }
  WriteFileAtomic(dir.Path(stem + ".csv"), csv_table.ToCsv());
  WriteFileAtomic(dir.Path(stem + ".md"), shown.ToMarkdown());
  WriteFileAtomic(dir.Path(stem + ".tex"), shown.ToLatex());
}

void AddTables(CLI::App* group) {
  auto* cmd = group->add_subcommand(
      "tables",
      "Study tables from the workflow's per-session outputs: per subject and per condition "
      "(sessions, demonstrations, grasp recognition, peg-in-hole success) as CSV, Markdown, "
      "LaTeX");
  SetExamples(
      cmd,
      {"pbdvr synth cohort --subjects 1 --sessions-per-subject 1 --seed 1 -o study",
       "pbdvr workflow inspect study/sessions/s01_1_routes.db -o results/s01_1_routes/info.json",
       "pbdvr demos study/sessions/s01_1_routes.db -o results/s01_1_routes/demos.csv",
       "pbdvr workflow tables --manifest study/manifest.csv --results results -o tables"},
      "Reads results/<session stem>/info.json and demos.csv | postures.csv | trials.csv by "
      "the\nmanifest's kind (the per-session steps of the Snakefile, here by hand); "
      "writes\nsubjects.{csv,md,tex} and conditions.{csv,md,tex}.");
  struct State {
    std::string manifest, results, out;
    std::vector<std::string> predictions;
  };
  auto st = std::make_shared<State>();
  cmd->add_option("--manifest", st->manifest, "the study's manifest.csv")->required();
  cmd->add_option("--results", st->results, "folder of per-session outputs")->required();
  cmd->add_option("--predictions", st->predictions,
                  "grasp predictions CSV(s) (subject,trial,label,predicted), each subject once");
  cmd->add_option("-o,--output", st->out, "output folder (replaced atomically)")->required();
  cmd->callback([st] {
    auto subjects = TallySubjects(st->manifest, st->results);
    for (const auto& file : st->predictions) {
      for (const auto& p : grasp::ReadPredictionsCsv(file)) {
        auto it = subjects.find(p.subject);
        if (it == subjects.end()) Fail("{}: subject '{}' is not in the manifest", file, p.subject);
        ++it->second.predicted;
        it->second.recognised += p.label == p.predicted;
      }
    }
    report::Table by_subject, by_condition;
    by_subject.caption = "Per-subject summary";
    by_subject.columns = {"subject", "condition"};
    by_subject.columns.insert(by_subject.columns.end(), kTallyColumns.begin(), kTallyColumns.end());
    std::map<std::string, Tally> conditions;
    for (const auto& [id, t] : subjects) {
      std::vector<std::string> row = {id, t.condition};
      const auto cells = Cells(t);
      row.insert(row.end(), cells.begin(), cells.end());
      by_subject.AddRow(row);
      conditions[t.condition].Add(t);
    }
    by_condition.caption = "Per-condition summary (pooled over subjects)";
    by_condition.columns = {"condition", "subjects"};
    by_condition.columns.insert(by_condition.columns.end(), kTallyColumns.begin(),
                                kTallyColumns.end());
    for (const auto& [name, t] : conditions) {
      std::vector<std::string> row = {name, std::to_string(t.subjects.size())};
      const auto cells = Cells(t);
      row.insert(row.end(), cells.begin(), cells.end());
      by_condition.AddRow(row);
    }
    AtomicDir dir(st->out);
    WriteTable(dir, "subjects", by_subject);
    WriteTable(dir, "conditions", by_condition);
    dir.Commit();
    fmt::print("wrote {}: {} subjects, {} conditions\n", st->out, subjects.size(),
               conditions.size());
  });
}

// "hmm.states=5,cluster.threshold=0.03" -> {("hmm.states", "5"), ...}
std::vector<std::pair<std::string, std::string>> ParseCombination(const std::string& label) {
  std::vector<std::pair<std::string, std::string>> out;
  std::stringstream ss(label);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError(fmt::format("sweep folder '{}': expected KEY=VALUE[,KEY=VALUE...]", label));
    }
    out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return out;
}

std::vector<std::string> LearnCells(const std::string& learn_dir) {
  const std::string file = (fs::path(learn_dir) / "summary.json").string();
  const Json s = ReadJsonFile(file);
  const Json& clusters = JsonRequire(s, "clusters", file);
  int fitted = 0, converged = 0;
  double control_points = 0, length = 0, max_error = 0;
  for (const auto& c : clusters) {
    converged += c.value("converged", false);
    if (!c.contains("trajectory")) continue;
    ++fitted;
    control_points += c.value("control_points", 0.0);
    length += c.value("length_m", 0.0);
    max_error = std::max(max_error, c.value("fit_max_error_m", 0.0));
  }
  return {std::to_string(s.value("num_demos", 0)),
          std::to_string(s.value("num_clusters", 0)),
          std::to_string(converged),
          std::to_string(fitted),
          Ratio(control_points, fitted, 1),
          Ratio(length, fitted, 3),
          fitted ? report::Fixed(max_error, 4) : ""};
}

void AddCompare(CLI::App* group) {
  auto* cmd = group->add_subcommand(
      "compare",
      "Comparison table of a parameter sweep: one row per learn output folder, named by its "
      "parent folder KEY=VALUE,KEY=VALUE (as the workflow's sweep writes them)");
  SetExamples(cmd,
              {"pbdvr synth ch4-exp4 --seed 1 -o demos.csv",
               "pbdvr learn demos.csv --hmm.states 8 -o sweep/hmm.states=8/learn",
               "pbdvr learn demos.csv --hmm.states 10 -o sweep/hmm.states=10/learn",
               "pbdvr workflow compare sweep/*/learn -o comparison"},
              "(The folders a sweep of the workflow writes, here by hand.) Columns: the swept "
              "keys, demos,\nclusters, converged, trajectories, control_points, length_m (means "
              "over trajectories),\nmax_fit_error_m. Writes comparison.{csv,md,tex}.");
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("LEARN_DIR", *dirs, "learn output folders .../KEY=VALUE,.../learn")->required();
  cmd->add_option("-o,--output", *out, "output folder (replaced atomically)")->required();
  cmd->callback([dirs, out] {
    report::Table t;
    t.caption = "Parameter sweep of learn";
    std::vector<std::string> keys;
    for (const auto& d : *dirs) {
      const std::string label = fs::path(d).lexically_normal().parent_path().filename().string();
      const auto combo = ParseCombination(label);
      std::vector<std::string> these, row;
      for (const auto& [k, v] : combo) {
        these.push_back(k);
        row.push_back(v);
      }
      if (keys.empty()) keys = these;
      if (these != keys) Fail("{}: swept keys differ from the first folder's", d);
      const auto cells = LearnCells(d);
      row.insert(row.end(), cells.begin(), cells.end());
      if (t.columns.empty()) {
        t.columns = keys;
        for (const char* c : {"demos", "clusters", "converged", "trajectories", "control_points",
                              "length_m", "max_fit_error_m"}) {
          t.columns.push_back(c);
        }
      }
      t.AddRow(row);
    }
    AtomicDir dir(*out);
    WriteTable(dir, "comparison", t);
    dir.Commit();
    fmt::print("wrote {}: {} combinations of {}\n", *out, t.rows.size(), fmt::join(keys, ", "));
  });
}

}  // namespace

void AddCommands_workflow_tables(CLI::App& app, Context& ctx) {
  CLI::App* group =
      GetOrAddGroup(app, "workflow",
                    "Batch reprocessing of a study with Snakemake (workflow/README.md): set up a "
                    "study folder, inspect sessions, study tables, sweep comparisons");
  AddTables(group);
  AddCompare(group);
  (void)ctx;
}

}  // namespace pbdvr::cli
