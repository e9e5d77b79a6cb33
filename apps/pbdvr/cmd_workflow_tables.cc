// `pbdvr workflow tables` (the study's per-subject and per-condition summaries) and
// `pbdvr workflow compare` (the parameter sweep's comparison table): the study-wide steps of
// workflow/Snakefile. Each writes CSV (empty cells where nothing was measured), Markdown and
// LaTeX from one table, into an output folder replaced atomically.

#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/report/study_tables.h"

namespace pbdvr::cli {
namespace {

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
    const report::StudyTablesResult r =
        report::MakeStudyTables({st->manifest, st->results, st->predictions});
    AtomicDir dir(st->out);
    report::WriteTableFiles(dir, "subjects", r.by_subject);
    report::WriteTableFiles(dir, "conditions", r.by_condition);
    dir.Commit();
    fmt::print("wrote {}: {}\n", st->out, r.summary);
  });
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
    const report::SweepComparisonResult r = report::MakeSweepComparison(*dirs);
    AtomicDir dir(*out);
    report::WriteTableFiles(dir, "comparison", r.table);
    dir.Commit();
    fmt::print("wrote {}: {}\n", *out, r.summary);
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
