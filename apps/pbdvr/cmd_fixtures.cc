// Virtual-fixture evaluation (thesis chapter 6): peg-in-hole trials from sessions, completion
// times, error rates, ANOVA and the best fixture per subject, Fitts' law regressions.

#include <map>
#include <memory>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "cli_inputs.h"
#include "cli_options.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/guidance/analysis.h"
#include "pbdvr/guidance/fitts.h"
#include "pbdvr/guidance/session_trials.h"
#include "pbdvr/report/table.h"
#include "pbdvr/session/inputs.h"

namespace pbdvr::cli {
namespace {

using namespace pbdvr::guidance;

report::Table ToReportTable(const TextTable& t) {
  report::Table r;
  r.caption = t.caption;
  r.columns = t.columns;
  for (const auto& row : t.rows) r.AddRow(row);
  r.note = t.note;
  return r;
}

// The trials CSV with the manifest's label columns appended (readers ignore extra columns):
// row k + 1 belongs to the input origin[k]. Trials rows are one line each (no quoted newlines).
std::string WithLabelColumns(const std::string& csv, const session::InputList& inputs,
                             const std::vector<size_t>& origin) {
  if (inputs.label_names.empty()) return csv;
  std::istringstream in(csv);
  std::ostringstream out;
  std::string line;
  for (size_t row = 0; std::getline(in, line); ++row) {
    out << line;
    const std::vector<std::string> labels =
        row == 0 ? inputs.label_names : inputs.Row(inputs.inputs[origin.at(row - 1)].labels);
    for (const auto& v : labels) {
      out << ',';
      std::ostringstream field;
      CsvWriter(field) << v;
      out << field.str();
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace

void AddCommands_fixtures(CLI::App& app, Context& ctx) {
  auto* group = GetOrAddGroup(app, "fixtures",
                              "Virtual fixtures (thesis ch. 6): peg-in-hole trials, completion "
                              "times, error rates, ANOVA, Fitts' law");
  SetExamples(group, {"pbdvr synth ch6-exp2 --seed 1 -o trials.csv",
                      "pbdvr fixtures analyze trials.csv -o analysis",
                      "pbdvr fixtures fitts trials.csv -o fitts.csv"});
  {
    auto* cmd = group->add_subcommand(
        "trials",
        "Peg-in-hole trials CSV from sessions: attempts from grasp to release of the peg, "
        "success from the peg and container poses, condition from trial_start/fixture_on");
    SetExamples(cmd, {"pbdvr synth ch6-session --seed 1 --subject s01 -o sessions/s01.db",
                      "pbdvr synth ch6-session --seed 2 --subject s02 -o sessions/s02.db",
                      "pbdvr fixtures trials sessions/s01.db sessions/s02.db -o trials.csv",
                      "pbdvr fixtures trials sessions -o trials_of_folder.csv"});
    struct State : StageFlags<SessionTrialsOptions> {
      InputArgs inputs;
      std::vector<std::string> sessions;
      std::string out;
    };
    auto st = std::make_shared<State>();
    st->inputs.Add(cmd, "SESSION", "session file(s)");
    cmd->add_option("-o,--output", st->out, "trials CSV to write")->required();
    st->Bind(cmd, "trials");
    cmd->callback([st] {
      st->Resolve();
      const session::InputList inputs = st->inputs.Expand({".db"});
      for (const auto& input : inputs.inputs) st->sessions.push_back(input.path);
      std::vector<Trial> all;
      std::vector<size_t> origin;  // input of each trial, for its manifest labels
      int tasks = 0, aborted = 0;
      {
        Progress progress("fixtures trials", st->sessions.size());
        // A task (experiment, subject, I_D, fixture) comes from one session: two sessions of
        // one subject with the same tasks would number their attempts twice.
        std::map<std::tuple<int, std::string, double, std::string>, std::string> task_source;
        for (size_t i = 0; i < st->sessions.size(); ++i) {
          const std::string& s = st->sessions[i];
          auto r = TrialsFromSession(st->options, s);
          for (const Trial& t : r.trials) {
            const auto [it, fresh] =
                task_source.emplace(std::make_tuple(t.experiment, t.subject, t.id, t.fixture), s);
            if (!fresh && it->second != s) {
              Fail(
                  "{} and {} both hold subject '{}' in experiment {} (I_D {}, fixture {}): "
                  "sessions of different subjects need different subject names (the "
                  "session's meta 'subject')",
                  it->second, s, t.subject, t.experiment, t.id, t.fixture);
            }
          }
          all.insert(all.end(), r.trials.begin(), r.trials.end());
          origin.insert(origin.end(), r.trials.size(), i);
          tasks += r.tasks;
          aborted += r.aborted_tasks;
          progress.Tick();
        }
      }
      if (all.empty()) Fail("no peg-in-hole attempts (grasp/release of the peg) in the sessions");
      // Checks the whole set as a reader would (two sessions of one subject and task would
      // number their attempts twice).
      std::ostringstream csv;
      WriteTrialsCsv(csv, all);
      ParseTrialsCsv(csv.str(), st->out);
      WriteFileAtomic(st->out, WithLabelColumns(csv.str(), inputs, origin));
      fmt::print("wrote {}: {} attempts in {} tasks ({} aborted) from {} session(s)\n", st->out,
                 all.size(), tasks, aborted, st->sessions.size());
    });
  }
  {
    auto* cmd = group->add_subcommand(
        "analyze",
        "Completion times, error rates (tables 6.2-6.7), ANOVA per difficulty, relative "
        "improvement (fig. 6.5) and best fixture per subject (fig. 6.6) of a trials CSV");
    SetExamples(cmd, {"pbdvr synth ch6-exp1 --seed 1 -o trials.csv",
                      "pbdvr fixtures analyze trials.csv -o analysis"});
    struct State : StageFlags<AnalysisOptions> {
      std::string in, out;
    };
    auto st = std::make_shared<State>();
    cmd->add_option("TRIALS", st->in,
                    "trials CSV (experiment,subject,id,fixture,attempt,"
                    "success,time_s)")
        ->required();
    cmd->add_option("-o,--output", st->out, "output folder (replaced atomically)")->required();
    st->Bind(cmd, "analysis");
    cmd->callback([st, &ctx] {
      st->Resolve();
      const AnalysisResult result = AnalyzeTrials(st->options, ReadTrialsCsv(st->in));
      AtomicDir dir(st->out);
      WriteAnalysisCsv(result, dir);
      for (const auto& t : AnalysisTables(result)) {
        const report::Table table = ToReportTable(t);
        WriteFileAtomic(dir.Path(t.stem + ".csv"), table.ToCsv());
        WriteFileAtomic(dir.Path(t.stem + ".md"), table.ToMarkdown());
        WriteFileAtomic(dir.Path(t.stem + ".tex"), table.ToLatex());
      }
      WriteFileAtomic(dir.Path("config.toml"), ResolvedConfig(st->registry, ctx));
      dir.Commit();
      fmt::print("wrote {}: {}\n", st->out, result.summary);
    });
  }
  {
    auto* cmd = group->add_subcommand(
        "fitts",
        "Fitts' law regressions T = a + b I_D (tables 6.8, 6.9) for every experiment, fixture "
        "and measure, from a trials CSV or a summary CSV");
    SetExamples(cmd, {"pbdvr fixtures fitts datasets/thesis/ch6_table6_2_exp1_times.csv --max-id "
                      "6.81 -o fitts.csv",
                      "pbdvr synth ch6-exp1 --seed 1 -o trials.csv",
                      "pbdvr fixtures fitts trials.csv -o fitts_trials.csv"});
    struct State : StageFlags<FittsOptions> {
      std::string in, out;
    };
    auto st = std::make_shared<State>();
    cmd->add_option("TABLE", st->in,
                    "trials CSV, or summary CSV experiment,fixture,id,mean_time,total_time")
        ->required();
    cmd->add_option("-o,--output", st->out, "fitts CSV: experiment,fixture,measure,b,a,r2,n")
        ->required();
    st->Bind(cmd, "fitts");
    cmd->callback([st] {
      st->Resolve();
      const FittsResult result = FitFitts(st->options, ReadFittsInput(st->in));
      WriteFileAtomic(st->out, FittsCsv(result));
      fmt::print("wrote {}: {}\n", st->out, result.summary);
    });
  }
}

}  // namespace pbdvr::cli
