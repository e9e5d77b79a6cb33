// Virtual-fixture evaluation (thesis chapter 6): peg-in-hole trials from sessions, completion
// times, error rates, ANOVA and the best fixture per subject, Fitts' law regressions.

#include <map>
#include <memory>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/fixtures/analysis.h"
#include "pbdvr/fixtures/fitts.h"
#include "pbdvr/fixtures/session_trials.h"
#include "pbdvr/report/table.h"

namespace pbdvr::cli {
namespace {

using namespace pbdvr::fixtures;

report::Table ToReportTable(const TextTable& t) {
  report::Table r;
  r.caption = t.caption;
  r.columns = t.columns;
  for (const auto& row : t.rows) r.AddRow(row);
  r.note = t.note;
  return r;
}

}  // namespace

void AddCommands_fixtures(CLI::App& app, Context& ctx) {
  auto* group = GetOrAddGroup(app, "fixtures",
                              "Virtual fixtures (thesis ch. 6): peg-in-hole trials, completion "
                              "times, error rates, ANOVA, Fitts' law");
  {
    auto* cmd = group->add_subcommand(
        "trials",
        "Peg-in-hole trials CSV from sessions: attempts from grasp to release of the peg, "
        "success from the peg and container poses, condition from trial_start/fixture_on");
    cmd->footer("Example:\n  pbdvr fixtures trials s01.db s02.db -o trials.csv");
    struct State : StageFlags<SessionTrialsOptions> {
      std::vector<std::string> sessions;
      std::string out;
    };
    auto st = std::make_shared<State>();
    cmd->add_option("SESSION", st->sessions, "session file(s)")->required();
    cmd->add_option("-o,--output", st->out, "trials CSV to write")->required();
    st->Bind(cmd, "trials");
    cmd->callback([st] {
      st->Resolve();
      std::vector<Trial> all;
      int tasks = 0, aborted = 0;
      {
        Progress progress("fixtures trials", st->sessions.size());
        // A task (experiment, subject, I_D, fixture) comes from one session: two sessions of
        // one subject with the same tasks would number their attempts twice.
        std::map<std::tuple<int, std::string, double, std::string>, std::string> task_source;
        for (const auto& s : st->sessions) {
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
      WriteFileAtomic(st->out, csv.str());
      fmt::print("wrote {}: {} attempts in {} tasks ({} aborted) from {} session(s)\n", st->out,
                 all.size(), tasks, aborted, st->sessions.size());
    });
  }
  {
    auto* cmd = group->add_subcommand(
        "analyze",
        "Completion times, error rates (tables 6.2-6.7), ANOVA per difficulty, relative "
        "improvement (fig. 6.5) and best fixture per subject (fig. 6.6) of a trials CSV");
    cmd->footer("Example:\n  pbdvr fixtures analyze trials.csv -o analysis/");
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
    cmd->footer(
        "Examples:\n"
        "  pbdvr fixtures fitts datasets/thesis/ch6_table6_2_exp1_times.csv --max-id 6.81 "
        "-o fitts.csv\n"
        "  pbdvr fixtures fitts trials.csv -o fitts.csv");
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
