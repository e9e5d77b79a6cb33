#include "pbdvr/report/study_tables.h"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/grasp/evaluation.h"
#include "pbdvr/grasp/postures.h"
#include "pbdvr/guidance/trials.h"
#include "pbdvr/session/demos.h"

namespace pbdvr::report {
namespace {

namespace fs = std::filesystem;

std::string Ratio(double num, int den, int decimals) {
  return den > 0 ? Fixed(num / den, decimals) : "";
}

void AddDemos(const std::string& path, StudyTally& t) {
  for (const auto& d : session::ReadDemonstrationsCsv(path)) {
    ++t.demos;
    if (d.t_s.size() > 1) t.demo_time_s += d.t_s.back() - d.t_s.front();
    for (size_t i = 1; i < d.position_m.size(); ++i) {
      t.path_m += (d.position_m[i] - d.position_m[i - 1]).norm();
    }
  }
}

void AddTrials(const std::string& path, StudyTally& t) {
  for (const auto& trial : guidance::ReadTrialsCsv(path)) {
    ++t.attempts;
    if (trial.success) {
      ++t.successes;
      t.success_time_s += trial.time_s;
    }
  }
}

// One tally per subject from its sessions' outputs in `results/<session stem>/`.
std::map<std::string, StudyTally> TallySubjects(const std::string& manifest_path,
                                                const fs::path& results) {
  const CsvTable m = ReadCsv(manifest_path);
  const int path = m.RequireColumn("path"), subject = m.RequireColumn("subject");
  const int condition = m.RequireColumn("condition"), kind = m.RequireColumn("kind");
  std::map<std::string, StudyTally> out;
  for (size_t i = 0; i < m.num_rows(); ++i) {
    StudyTally& t = out[m.Text(i, subject)];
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

std::vector<std::string> Cells(const StudyTally& t) {
  return {std::to_string(t.sessions),
          Fixed(t.duration_s, 1),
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

Table TallyTable(std::string caption, std::vector<std::string> columns) {
  Table t;
  t.caption = std::move(caption);
  t.columns = std::move(columns);
  t.columns.insert(t.columns.end(), kTallyColumns.begin(), kTallyColumns.end());
  return t;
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
          fitted ? Fixed(max_error, 4) : ""};
}

}  // namespace

void StudyTally::Add(const StudyTally& o) {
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

StudyTablesResult MakeStudyTables(const StudyTablesInput& input) {
  StudyTablesResult r;
  r.subjects = TallySubjects(input.manifest_csv, input.results_dir);
  for (const auto& file : input.prediction_csvs) {
    for (const auto& p : grasp::ReadPredictionsCsv(file)) {
      auto it = r.subjects.find(p.subject);
      if (it == r.subjects.end()) Fail("{}: subject '{}' is not in the manifest", file, p.subject);
      ++it->second.predicted;
      it->second.recognised += p.label == p.predicted;
    }
  }
  r.by_subject = TallyTable("Per-subject summary", {"subject", "condition"});
  for (const auto& [id, t] : r.subjects) {
    std::vector<std::string> row = {id, t.condition};
    const auto cells = Cells(t);
    row.insert(row.end(), cells.begin(), cells.end());
    r.by_subject.AddRow(row);
    r.conditions[t.condition].Add(t);
  }
  r.by_condition =
      TallyTable("Per-condition summary (pooled over subjects)", {"condition", "subjects"});
  for (const auto& [name, t] : r.conditions) {
    std::vector<std::string> row = {name, std::to_string(t.subjects.size())};
    const auto cells = Cells(t);
    row.insert(row.end(), cells.begin(), cells.end());
    r.by_condition.AddRow(row);
  }
  r.summary = fmt::format("{} subjects, {} conditions", r.subjects.size(), r.conditions.size());
  return r;
}

std::vector<std::pair<std::string, std::string>> ParseSweepCombination(const std::string& label) {
  std::vector<std::pair<std::string, std::string>> out;
  std::stringstream ss(label);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      Fail("sweep folder '{}': expected KEY=VALUE[,KEY=VALUE...]", label);
    }
    out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return out;
}

SweepComparisonResult MakeSweepComparison(const std::vector<std::string>& learn_dirs) {
  SweepComparisonResult r;
  r.table.caption = "Parameter sweep of learn";
  for (const auto& d : learn_dirs) {
    const std::string label = fs::path(d).lexically_normal().parent_path().filename().string();
    std::vector<std::string> these, row;
    for (const auto& [k, v] : ParseSweepCombination(label)) {
      these.push_back(k);
      row.push_back(v);
    }
    if (r.keys.empty()) r.keys = these;
    if (these != r.keys) Fail("{}: swept keys differ from the first folder's", d);
    const auto cells = LearnCells(d);
    row.insert(row.end(), cells.begin(), cells.end());
    if (r.table.columns.empty()) {
      r.table.columns = r.keys;
      for (const char* c : {"demos", "clusters", "converged", "trajectories", "control_points",
                            "length_m", "max_fit_error_m"}) {
        r.table.columns.push_back(c);
      }
    }
    r.table.AddRow(row);
  }
  r.summary = fmt::format("{} combinations of {}", r.table.rows.size(), fmt::join(r.keys, ", "));
  return r;
}

void WriteTableFiles(const AtomicDir& dir, const std::string& stem, const Table& table) {
  Table shown = table;
  for (auto& row : shown.rows) {
    for (auto& cell : row) {
      if (cell.empty()) cell = Empty();
    }
  }
  WriteFileAtomic(dir.Path(stem + ".csv"), table.ToCsv());
  WriteFileAtomic(dir.Path(stem + ".md"), shown.ToMarkdown());
  WriteFileAtomic(dir.Path(stem + ".tex"), shown.ToLatex());
}

}  // namespace pbdvr::report
