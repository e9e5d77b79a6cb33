#pragma once
// Glue between the options registry and CLI11, shared by every command group.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::cli {

struct Context {
  int exit_code = 0;      // set by a command that ran but found problems (validate: 1)
  std::string argv_line;  // the command line as typed, for resolved configs
};

// Adds `--config FILE` (repeatable) and one `--<section>.<name>` flag (plus aliases) per
// registry field to `cmd`, each with its comment and default in --help. Call Resolve() first
// thing in the command's callback: it applies the config files, then the flags given.
class OptionBinding {
 public:
  OptionBinding(CLI::App* cmd, OptionRegistry* registry);
  void Resolve();
  const std::vector<std::string>& config_files() const { return config_files_; }

 private:
  OptionRegistry* registry_;
  std::vector<std::string> config_files_;
  std::vector<std::pair<std::string, std::string>> flags_;  // key, value in command-line order
};

// A command's State derives from StageFlags<Options> to get one stage's Options bound to its
// flags: Bind() describes the options (Options::Describe) and adds the flags; Resolve(), first
// thing in the callback, applies config files and flags and then Options::Check() (a failed
// check is a usage error).
template <typename Options>
struct StageFlags {
  Options options;
  OptionRegistry registry;
  std::unique_ptr<OptionBinding> binding;

  void Bind(CLI::App* cmd, std::string_view section) {
    options.Describe(registry, section);
    binding = std::make_unique<OptionBinding>(cmd, &registry);
  }
  void Resolve() {
    binding->Resolve();
    if (std::string why = options.Check(); !why.empty()) throw UsageError(why);
  }
};

// The subcommand `name` of `app`, created with `description` if no other group made it yet
// (several files add subcommands under one group, e.g. `calibrate glove`, `calibrate
// registration`).
CLI::App* GetOrAddGroup(CLI::App& app, const std::string& name, const std::string& description);

// The one way a command shows its worked examples in --help: an "Example:" (one command) or
// "Examples:" section of `commands`, shell command lines starting with `pbdvr`, each indented
// by two spaces and wrapped with " \\" continuation lines; `before` and `after` are free text
// around it. They run as written, in order, from the repository root (or an empty folder that
// sees its datasets/ and experiments/): they make every file they read or read one the
// repository ships. tests/cli/examples_test.cc runs every command's examples that way.
void SetExamples(CLI::App* cmd, const std::vector<std::string>& commands,
                 std::string_view after = "", std::string_view before = "");
// The same for the few commands whose examples need what a test cannot give (a person wearing
// the glove, minutes of work): the section is "Example (not run by the tests: WHY):", and
// examples_test.cc lists these commands by name.
void SetExamplesNotRun(CLI::App* cmd, std::string_view why,
                       const std::vector<std::string>& commands, std::string_view after = "",
                       std::string_view before = "");

// The resolved configuration of a run, with the version and command line as a comment header.
std::string ResolvedConfig(const OptionRegistry& registry, const Context& ctx,
                           uint64_t seed_or_zero = 0);

}  // namespace pbdvr::cli
