#pragma once
// Glue between the options registry and CLI11, shared by every command group.

#include <functional>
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

// The words of the command line being run (main sets them once), so that a command adds only
// the `--<section>.<name>` flags given on it (all of them for --help): adding each of learn's
// 120, CLI11 checked its names against all the earlier ones, 2M instructions of every run.
void SetCommandLine(int argc, char** argv);

// Adds `--config FILE` (repeatable) to `cmd`, and on AddFieldFlags() one `--<section>.<name>`
// flag (plus aliases) per registry field, each with its comment and default in --help;
// Resolve() applies the config files, then the flags given. Commands use it through Flags.
class OptionBinding {
 public:
  OptionBinding(CLI::App* cmd, OptionRegistry* registry);
  void AddFieldFlags(CLI::App* cmd);
  void Resolve();
  const std::vector<std::string>& config_files() const { return config_files_; }

 private:
  OptionRegistry* registry_;
  std::vector<std::string> config_files_;
  std::vector<std::pair<std::string, std::string>> flags_;  // key, value in command-line order
};

// The one way a command binds the library's Options to its flags. A command's State derives
// from StageFlags<Options> (its main stage in `options`) and names every other Options it
// takes, each with its section, in the order --help and the resolved config list them:
//
//   struct State : StageFlags<task::ProgramOptions> {
//     scene::GraspOptions grasp;
//     std::string in, out;  // plain arguments stay CLI11 options
//   };
//   st->Add(st->grasp, "grasp");              // --grasp.* flags, [grasp] keys, grasp.Check()
//   st->Alias("grasp.snap_fixture", "snap");  // --snap, short for --grasp.snap_fixture
//   st->Add(st->options, "program");
//   st->Bind(cmd);                            // --config and the flags, placed in --help here
//   cmd->callback([st] { st->Resolve(); ... });
//
// Resolve(), first thing in the callback, applies config files, then the flags given, then
// every Check() in the order added (a failed check is a usage error). With one Options,
// `st->Bind(cmd, "section")` adds `options` and binds in one call.
class Flags {
 public:
  Flags() = default;
  Flags(const Flags&) = delete;  // the bound flags and checks point into this object
  Flags& operator=(const Flags&) = delete;

  // Describes `options` (Options::Describe) under `section` and runs its Check() on Resolve().
  // `options` must outlive this object (it is a member of the same State).
  template <typename Options>
  void Add(Options& options, std::string_view section) {
    options.Describe(registry, section);
    AddCheck([&options] { return options.Check(); });
  }
  // The same for Options that name their own sections (`Describe(OptionRegistry&)`).
  template <typename Options>
  void Add(Options& options) {
    options.Describe(registry);
    AddCheck([&options] { return options.Check(); });
  }
  // A check run on Resolve() after the checks added before it: empty when valid, else the
  // usage error.
  void AddCheck(std::function<std::string()> check) { checks_.push_back(std::move(check)); }
  // A short flag name for an existing key: `--states` for `hmm.states`.
  void Alias(std::string_view key, std::string_view alias) { registry.Alias(key, alias); }
  // Adds --config to `cmd`, and one flag per registered field when `cmd` is parsed (CLI11 checks
  // each new flag against every earlier one of its command: binding every command's flags at
  // start was half of each run's start-up). Call after every Add and Alias.
  void Bind(CLI::App* cmd);
  // Runs `f` once the field flags exist (before `cmd` parses its arguments), e.g. to make two
  // of them exclusive.
  void AfterBind(std::function<void()> f) { after_bind_.push_back(std::move(f)); }
  void Resolve();

  OptionRegistry registry;  // every field added, for ResolvedConfig

 private:
  std::unique_ptr<OptionBinding> binding_;
  std::vector<std::function<std::string()>> checks_;
  std::vector<std::function<void()>> after_bind_;
};

template <typename Options>
struct StageFlags : Flags {
  Options options;

  using Flags::Bind;
  void Bind(CLI::App* cmd, std::string_view section) {
    Add(options, section);
    Flags::Bind(cmd);
  }
};

// Throws UsageError(why) when `why` is not empty: a Check() of a value typed on the command line
// (the Python bindings' RequireValid does the same for their arguments).
void RequireValid(const std::string& why);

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
