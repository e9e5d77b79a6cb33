// The thesis report and experiment runs.

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/core/error.h"
#include "pbdvr/report/thesis_report.h"

namespace pbdvr::cli {

void AddCommands_report(CLI::App& app, Context& ctx) {
  auto* group = GetOrAddGroup(app, "report", "Regenerate reports");
  SetExamplesNotRun(group,
                    "the full report runs minutes; the quick one is pbdvr report thesis --help's",
                    {"pbdvr report thesis -o reports/thesis"},
                    "scripts/demo.sh builds pbdvr and runs it; start at reports/thesis/README.md.");
  auto* cmd = group->add_subcommand(
      "thesis",
      "Regenerate every table and figure of the thesis that pbdvr can (synthetic data "
      "from fixed seeds, thesis numbers beside ours) into a folder with an index");
  SetExamples(cmd, {"pbdvr report thesis --quick -o thesis-quick"},
              "The full report (about 100 s on 2 cores; scripts/demo.sh runs it): pbdvr report "
              "thesis -o reports/thesis");
  auto out = std::make_shared<std::string>();
  auto options = std::make_shared<report::ReportOptions>();
  cmd->add_option("-o,--output", *out, "report folder (replaced atomically)")->required();
  cmd->add_option("--seed", options->random_seed, "seed of every synthetic experiment (default 1)");
  cmd->add_flag("--quick", options->quick, "fewer repetitions (for tests); the report says so");
  cmd->add_option("--python", options->python, "Python interpreter for the figure scripts");
  cmd->add_option("--viewer-figures", options->viewer_figures,
                  "screenshots of the 3D viewer beside the matplotlib figures (node, chromium): "
                  "auto (full report only; quick mode builds the pages), on (quick mode too), off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  cmd->callback([out, options] { fmt::print("{}\n", report::BuildThesisReport(*out, *options)); });
}

}  // namespace pbdvr::cli
