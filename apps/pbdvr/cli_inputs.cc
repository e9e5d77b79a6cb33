#include "cli_inputs.h"

#include "pbdvr/core/error.h"

namespace pbdvr::cli {

void InputArgs::Add(CLI::App* cmd, const std::string& name, const std::string& what) {
  cmd->add_option(name, args,
                  what +
                      "; a folder means its .db and .csv files (sorted), a CSV whose first "
                      "column is `path` is a manifest (its other columns label the outputs)")
      ->required();
  cmd->add_flag("--recursive", recursive, "also read the files in sub-folders of a folder");
}

session::InputList InputArgs::Expand(std::vector<std::string> extensions) const {
  session::ExpandOptions o;
  o.recursive = recursive;
  o.extensions = std::move(extensions);
  return session::ExpandInputs(args, o);
}

void PositionArgs::AddTo(Flags& flags) {
  csv.input.Describe(flags.registry, "input");
  flags.AddCheck([this] {
    if (no_plausibility_check) csv.input.plausibility_check = false;
    return csv.Check();
  });
}

void PositionArgs::AddFlags(CLI::App* cmd, bool only_check) {
  cmd->add_flag("--no-plausibility-check", no_plausibility_check,
                "read positions that do not look like metres of a human demonstration "
                "(same as [input] plausibility_check = false)");
  if (only_check) return;
  cmd->add_option("--rate-hz", csv.rate_hz,
                  "sample rate assumed for CSV input without a t column (Hz)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--planar", csv.planar,
                "demonstrations CSV with x,y and no z column (planar data): read with z = 0");
}

}  // namespace pbdvr::cli
