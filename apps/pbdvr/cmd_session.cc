// Session files: info, validate, import (export is in cmd_export.cc).

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/core/error.h"
#include "pbdvr/session/array_import.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/inspect.h"
#include "pbdvr/session/plain_text.h"
#include "pbdvr/session/session.h"

namespace pbdvr::cli {

void AddCommands_session(CLI::App& app, Context& ctx) {
  {
    auto* cmd = app.add_subcommand("info", "One-screen summary of a session file");
    cmd->footer("Example:\n  pbdvr info /tmp/a.db");
    auto path = std::make_shared<std::string>();
    cmd->add_option("SESSION", *path, "session file (.db)")->required();
    cmd->callback(
        [path] { fmt::print("{}", session::SessionSummary(session::SessionReader(*path))); });
  }
  {
    auto* cmd = app.add_subcommand(
        "validate",
        "Check a session: schema, monotonic time per device, finite values, unit "
        "quaternions, gaps, event pairing. Exit 0 when clean, 1 with one line per "
        "problem otherwise");
    cmd->footer("Example:\n  pbdvr validate /tmp/a.db --validate.max_gap_s 0.1");
    struct State {
      std::string path;
      session::ValidateOptions options;
      OptionRegistry registry;
      std::unique_ptr<OptionBinding> binding;
    };
    auto st = std::make_shared<State>();
    cmd->add_option("SESSION", st->path, "session file")->required();
    st->options.Describe(st->registry, "validate");
    st->binding = std::make_unique<OptionBinding>(cmd, &st->registry);
    cmd->callback([st, &ctx] {
      st->binding->Resolve();
      if (auto why = st->options.Check(); !why.empty()) throw UsageError(why);
      const auto problems = session::ValidateSession(st->path, st->options);
      for (const auto& p : problems) fmt::print("{}\n", p);
      if (problems.empty()) {
        fmt::print("{}: ok\n", st->path);
      } else {
        fmt::print(stderr, "pbdvr: {}: {} problem line(s)\n", st->path, problems.size());
        ctx.exit_code = 1;
      }
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "import",
        "Build a session from plain-text CSV: demonstrations (demo,t,x,y,z; t optional), "
        "or tracker / glove / events CSV as written by export; or demonstrations from one "
        "MATLAB (.mat) or NumPy (.npy, .npz) file");
    cmd->footer(
        "Examples:\n"
        "  pbdvr import demos.csv -o demos.db\n"
        "  pbdvr import datasets/kinesthetic-3d/3D-pick-box.csv --rate-hz 97 -o box.db\n"
        "  pbdvr import datasets/kinesthetic-3d/2D_multi-behavior.csv --planar -o 2d.db\n"
        "  pbdvr import tracker.csv glove.csv events.csv -o session.db\n"
        "  pbdvr import datasets/arrays/example_demos.mat --import.units mm -o /tmp/arr.db\n"
        "    (MATLAB .mat v5/v7/v7.3, NumPy .npy/.npz: layouts in datasets/README.md)");
    auto files = std::make_shared<std::vector<std::string>>();
    auto out = std::make_shared<std::string>();
    auto options = std::make_shared<session::ImportOptions>();
    cmd->add_option("FILE", *files, "CSV file(s), or one .mat/.npy/.npz file")->required();
    cmd->add_option("-o,--output", *out, "session file to write")->required();
    cmd->add_option("--rate-hz", options->rate_hz,
                    "sample rate for demonstrations CSV without a t column (default 100)");
    cmd->add_flag("--planar", options->planar,
                  "demonstrations CSV with x,y and no z column (planar data): z = 0");
    cmd->add_flag("--overwrite", options->overwrite, "replace an existing session file");
    // MATLAB / NumPy arrays (session/array_import.h): their own --import.* options.
    auto arrays = std::make_shared<StageFlags<session::ArrayImportOptions>>();
    arrays->Bind(cmd, "import");
    cmd->callback([files, out, options, arrays] {
      arrays->Resolve();
      if (!(options->rate_hz > 0)) throw UsageError("--rate-hz must be positive");
      if (files->size() == 1 && session::IsArrayFile(files->front())) {
        arrays->options.rate_hz = options->rate_hz;
        session::WriteDemonstrationsSession(
            *out, session::ReadArrayDemonstrations(files->front(), arrays->options),
            options->overwrite);
      } else {
        session::ImportCsv(*files, *out, *options);
      }
      const session::SessionReader r(*out);
      fmt::print("wrote {}: {} tracker samples, {} glove samples, {} events\n", *out,
                 r.CountTrackerSamples(), r.CountGloveSamples(), r.Events().size());
    });
  }
}

}  // namespace pbdvr::cli
