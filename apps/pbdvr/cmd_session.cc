// Session files: info, validate, import (export is in cmd_export.cc).

#include <fmt/format.h>

#include <filesystem>

#include "cli_inputs.h"
#include "cli_options.h"
#include "pbdvr/core/error.h"
#include "pbdvr/session/array_import.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/inputs.h"
#include "pbdvr/session/inspect.h"
#include "pbdvr/session/plain_text.h"
#include "pbdvr/session/positions.h"
#include "pbdvr/session/session.h"

namespace pbdvr::cli {
namespace {

// One argument naming a file (not a folder, pattern or manifest): the detailed one-file output.
bool SingleFile(const std::vector<std::string>& args) {
  if (args.size() != 1) return false;
  std::error_code ec;
  if (std::filesystem::is_directory(args[0], ec)) return false;
  if (!std::filesystem::exists(args[0], ec))
    return args[0].find_first_of("*?[") == std::string::npos;
  return std::filesystem::path(args[0]).extension() != ".csv" || !session::IsManifestCsv(args[0]);
}

// " [subject=s01, condition=vr]" for an input from a manifest, "" otherwise.
std::string LabelText(const session::Labels& labels) {
  if (labels.empty()) return {};
  std::string out;
  for (const auto& [k, v] : labels) out += fmt::format("{}{}={}", out.empty() ? "" : ", ", k, v);
  return " [" + out + "]";
}

}  // namespace

void AddCommands_session(CLI::App& app, Context& ctx) {
  {
    auto* cmd = app.add_subcommand(
        "info",
        "One-screen summary of a session file; with several files, a folder or a manifest, one "
        "line per file and a total");
    SetExamples(cmd, {"pbdvr synth ch4-exp1 --seed 1 -o s/a.db", "pbdvr info s/a.db",
                      "pbdvr synth ch4-exp1 --seed 2 -o s/b.db", "pbdvr info s"});
    auto in = std::make_shared<InputArgs>();
    in->Add(cmd, "SESSION", "session file(s) (.db)");
    cmd->callback([in] {
      if (SingleFile(in->args)) {
        fmt::print("{}", session::SessionSummary(session::SessionReader(in->args[0])));
        return;
      }
      const auto list = in->Expand({".db"});
      session::SessionCounts total;
      for (const auto& input : list.inputs) {
        const session::SessionCounts c = session::CountSession(session::SessionReader(input.path));
        fmt::print("{}{}: {}\n", input.path, LabelText(input.labels), session::OneLine(c));
        total.Add(c);
      }
      fmt::print("total: {} sessions, {}\n", list.inputs.size(), session::OneLine(total));
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "validate",
        "Check sessions: schema, monotonic time per device, finite values, unit "
        "quaternions, gaps, event pairing. Exit 0 when clean, 1 otherwise. One file: one "
        "line per problem; several files, a folder or a manifest: one line per file and a "
        "total");
    SetExamples(cmd,
                {"pbdvr synth ch4-exp1 --seed 1 -o s/a.db",
                 "pbdvr validate s/a.db --validate.max_gap_s 0.1", "pbdvr validate s --recursive"});
    struct State : StageFlags<session::ValidateOptions> {
      InputArgs inputs;
    };
    auto st = std::make_shared<State>();
    st->inputs.Add(cmd, "SESSION", "session file(s)");
    st->Bind(cmd, "validate");
    cmd->callback([st, &ctx] {
      st->Resolve();
      if (SingleFile(st->inputs.args)) {
        const std::string& path = st->inputs.args[0];
        const auto problems = session::ValidateSession(path, st->options);
        for (const auto& p : problems) fmt::print("{}\n", p);
        if (problems.empty()) {
          fmt::print("{}: ok\n", path);
        } else {
          fmt::print(stderr, "pbdvr: {}: {} problem line(s)\n", path, problems.size());
          ctx.exit_code = 1;
        }
        return;
      }
      const auto list = st->inputs.Expand({".db"});
      size_t failed = 0;
      for (const auto& input : list.inputs) {
        const auto problems = session::ValidateSession(input.path, st->options);
        const std::string where = input.path + LabelText(input.labels);
        if (problems.empty()) {
          fmt::print("{}: ok\n", where);
          continue;
        }
        ++failed;
        // The first problem without its repeated file name; `validate FILE` lists them all.
        std::string first = problems.front();
        if (first.rfind(input.path + ": ", 0) == 0) first.erase(0, input.path.size() + 2);
        fmt::print("{}: {} problem line(s), first: {}\n", where, problems.size(), first);
      }
      fmt::print("total: {} sessions, {} ok, {} with problems\n", list.inputs.size(),
                 list.inputs.size() - failed, failed);
      if (failed) {
        fmt::print(stderr, "pbdvr: {} of {} sessions have problems\n", failed, list.inputs.size());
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
    SetExamples(
        cmd,
        {"pbdvr import datasets/kinesthetic-3d/3D-pick-box.csv --rate-hz 97 -o box.db",
         "pbdvr import datasets/kinesthetic-3d/2D_multi-behavior.csv --planar -o 2d.db",
         "pbdvr import datasets/examples/pick-box-mm.csv --units mm --columns "
         "demo=trial,t=time,x=px,y=py,z=pz -o mm.db",
         "pbdvr export box.db --what tracker -o csv/tracker.csv && pbdvr export box.db --what "
         "events -o csv/events.csv && pbdvr import csv -o again.db",
         "pbdvr import datasets/arrays/example_demos.mat --units mm -o arr.db"},
        "MATLAB .mat v5/v7/v7.3 and NumPy .npy/.npz layouts: datasets/README.md.\nPositions are "
        "read in --units (m) and refused when they cannot be metres of a human\ndemonstration "
        "(span over 10 m or 95th-percentile speed over 10 m/s).");
    struct State : StageFlags<session::ArrayImportOptions> {
      InputArgs inputs;
      std::string out;
      PositionArgs positions;
      bool overwrite = false;
    };
    auto st = std::make_shared<State>();
    st->inputs.Add(cmd, "FILE", "CSV file(s), or one .mat/.npy/.npz file");
    cmd->add_option("-o,--output", st->out, "session file to write")->required();
    st->positions.AddFlags(cmd);
    cmd->add_flag("--overwrite", st->overwrite, "replace an existing session file");
    st->positions.AddTo(*st);
    st->Bind(cmd, "import");
    cmd->callback([st] {
      st->Resolve();
      const auto& in = st->positions.csv.input;
      if (st->inputs.args.size() == 1 && session::IsArrayFile(st->inputs.args.front())) {
        // One set of units and one rate for every format: --units and --rate-hz.
        session::ArrayImportOptions arrays = st->options;
        if (arrays.units == session::LengthUnit::kMetre) arrays.units = in.units;
        arrays.rate_hz = st->positions.csv.rate_hz;
        const std::string& file = st->inputs.args.front();
        const auto demos = session::ReadArrayDemonstrations(file, arrays);
        std::vector<session::PositionTrack> tracks;
        std::vector<std::string> names;
        for (const auto& d : demos) names.push_back("demo " + std::to_string(d.index));
        for (size_t i = 0; i < demos.size(); ++i) {
          tracks.push_back({names[i], &demos[i].t_s, &demos[i].position_m});
        }
        const bool no_t = arrays.columns != "auto" && arrays.columns.find('t') == std::string::npos;
        session::CheckPlausiblePositions(tracks, file, in, no_t);
        session::WriteDemonstrationsSession(st->out, demos, st->overwrite);
      } else {
        session::ImportOptions options;
        options.rate_hz = st->positions.csv.rate_hz;
        options.planar = st->positions.csv.planar;
        options.input = in;
        options.overwrite = st->overwrite;
        std::vector<std::string> files;
        for (const auto& input : st->inputs.Expand({".csv"}).inputs) files.push_back(input.path);
        session::ImportCsv(files, st->out, options);
      }
      const session::SessionReader r(st->out);
      fmt::print("wrote {}: {} tracker samples, {} glove samples, {} events\n", st->out,
                 r.CountTrackerSamples(), r.CountGloveSamples(), r.Events().size());
    });
  }
}

}  // namespace pbdvr::cli
