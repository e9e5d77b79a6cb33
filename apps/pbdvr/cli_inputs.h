#pragma once
// How commands take sessions and demonstrations files, the same everywhere: files, folders
// (--recursive), glob patterns and manifests (session/inputs.h), and how positions in CSV
// input are read (--units, --columns, --no-plausibility-check, --rate-hz, --planar;
// session/positions.h).

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_options.h"
#include "pbdvr/core/options.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/inputs.h"

namespace pbdvr::cli {

// The positional inputs of a command plus --recursive.
struct InputArgs {
  std::vector<std::string> args;
  bool recursive = false;

  // `what` describes the files, e.g. "session file(s) or demonstrations CSV(s)".
  void Add(CLI::App* cmd, const std::string& name, const std::string& what);
  session::InputList Expand(std::vector<std::string> extensions = {".db", ".csv"}) const;
};

// How positions are read: [input] options in the registry (aliases --units, --columns) plus
// the plain flags --no-plausibility-check and, with AddCsvFlags, --rate-hz and --planar.
struct PositionArgs {
  session::DemoCsvOptions csv;
  bool no_plausibility_check = false;

  // Adds the [input] options to `flags` (before flags.Bind) with a check (csv.Check(): the rate
  // and [input]) that first applies --no-plausibility-check.
  void AddTo(Flags& flags);
  // --no-plausibility-check (and --rate-hz, --planar unless `only_check`).
  void AddFlags(CLI::App* cmd, bool only_check = false);
};

}  // namespace pbdvr::cli
