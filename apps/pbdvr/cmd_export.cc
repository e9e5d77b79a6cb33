// pbdvr export: a session's tables as CSV, or a session, a learn output, a simulate output or a
// trajectory as MCAP (ROS 2 messages) for Foxglove and rosbag2.

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/export/mcap_export.h"
#include "pbdvr/session/plain_text.h"

namespace pbdvr::cli {

void AddCommands_export(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "export",
      "Write a session's data as CSV (demos, tracker, glove, events), or a session, a learn or "
      "simulate output folder or a trajectory JSON as MCAP with ROS 2 messages");
  SetExamples(cmd,
              {"pbdvr synth ch4-exp1 --seed 1 -o take.db",
               "pbdvr export take.db --what demos -o take_demos.csv",
               "pbdvr export take.db --what glove -o take_glove.csv",
               "pbdvr export take.db --what mcap -o take.mcap"},
              "",
              "CSV: demos demo,t,x,y,z (grasped object between grasp and release); "
              "tracker\ndevice_id,station,t,x,y,z,qw,qx,qy,qz; glove device_id,t,a0..; events "
              "t,kind,object,data_json.\nMCAP: topics and message types are listed in "
              "datasets/README.md (\"MCAP export\");\nopen the file in Foxglove, or with rosbag2's "
              "MCAP storage (ros2 bag info take.mcap).");
  struct State : StageFlags<exporter::McapExportOptions> {
    std::string path, what = "demos", out;
  };
  auto st = std::make_shared<State>();
  cmd->add_option("INPUT", st->path,
                  "session file (CSV and MCAP); learn or simulate output folder or trajectory "
                  "JSON (MCAP)")
      ->required();
  cmd->add_option("--what", st->what, "demos|tracker|glove|events|mcap")->required();
  cmd->add_option("-o,--output", st->out, "file to write (replaced atomically)")->required();
  st->Bind(cmd, "mcap");
  cmd->callback([st] {
    st->Resolve();
    if (st->what == "mcap") {
      const auto r = exporter::ExportMcap(st->options, st->path, st->out);
      fmt::print("wrote {}: {}\n", st->out, r.summary);
      return;
    }
    RequireRegularFile(st->path, "a session file");
    RequireValid(session::CheckPlainTextKind(st->what));  // typed on the command line
    const auto kind = session::ParsePlainTextKind(st->what);
    const size_t rows = session::ExportCsv(st->path, kind, st->out);
    fmt::print("wrote {}: {} rows of {}\n", st->out, rows, st->what);
  });
}

}  // namespace pbdvr::cli
