// pbdvr: robot programming by demonstration. The CLI is a table of command groups; each
// group lives in its own cmd_<group>.cc and only parses, builds Options, calls the library and
// prints a summary. Exit codes: 0 ok, 1 bad input or problems found, 2 usage error.

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "cli_options.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/memory.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/version.h"

namespace pbdvr::cli {
#define PBDVR_GROUP(g, commands) void AddCommands_##g(CLI::App& app, Context& ctx);
#include "pbdvr_command_groups.inc"
#undef PBDVR_GROUP

namespace {

// A group file and the top-level commands it defines (CMakeLists.txt's table).
struct Group {
  void (*add)(CLI::App&, Context&);
  std::string_view name;
  std::string_view commands;  // separated by ';'
};

constexpr Group kGroups[] = {
#define PBDVR_GROUP(g, commands) {&AddCommands_##g, #g, commands},
#include "pbdvr_command_groups.inc"
#undef PBDVR_GROUP
};

bool Lists(std::string_view commands, std::string_view name) {
  for (std::size_t begin = 0; begin <= commands.size();) {
    const std::size_t end = std::min(commands.find(';', begin), commands.size());
    if (commands.substr(begin, end - begin) == name) return true;
    begin = end + 1;
  }
  return false;
}

// The command a command line runs: its first word that is neither an option nor the value of
// the one top-level option taking a value (empty when there is none: `pbdvr --help`).
std::string_view CommandIn(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--threads") {
      ++i;
    } else if (arg.empty() || arg[0] != '-') {
      return arg;
    }
  }
  return {};
}

// What a group's building changed at the top level: for each command, its subcommands and
// options counted, to tell the commands a group added or extended.
std::map<std::string, std::pair<std::size_t, std::size_t>> TopLevel(const CLI::App& app) {
  std::map<std::string, std::pair<std::size_t, std::size_t>> counts;
  for (const CLI::App* cmd : app.get_subcommands([](const CLI::App*) { return true; })) {
    counts[cmd->get_name()] = {cmd->get_subcommands({}).size(), cmd->get_options({}).size()};
  }
  return counts;
}

// Every group, each checked against the table: a command missing from it would never be
// found by the one-group path below.
void AddAllGroups(CLI::App& app, Context& ctx) {
  for (const Group& group : kGroups) {
    const auto before = TopLevel(app);
    group.add(app, ctx);
    for (const auto& [command, counts] : TopLevel(app)) {
      const auto it = before.find(command);
      if ((it == before.end() || it->second != counts) && !Lists(group.commands, command)) {
        throw std::logic_error(fmt::format(
            "command group {} defines `{}`, which apps/pbdvr/CMakeLists.txt does not list for it",
            group.name, command));
      }
    }
  }
}

// Building all 170 commands took 2.9 ms of every run (half of pbdvr's start-up); a command
// line needs only the groups that define its command.
void AddGroupsFor(std::string_view command, CLI::App& app, Context& ctx) {
  bool found = false;
  for (const Group& group : kGroups) {
    if (!command.empty() && Lists(group.commands, command)) {
      group.add(app, ctx);
      found = true;
    }
  }
  // No command, or one pbdvr does not have: every group, for the list of commands in --help
  // and in CLI11's message.
  if (!found) AddAllGroups(app, ctx);
}

}  // namespace
}  // namespace pbdvr::cli

int main(int argc, char** argv) {
  using namespace pbdvr;
  // Every command is a batch job or a server of bounded size: freed memory is kept for reuse.
  KeepFreedMemory();
  // Never destroyed: taking apart 170 commands' options after the one that ran took 1.6M of
  // the 13.6M instructions of a short run (callgrind). Held by a static so that the leak checker
  // sees it as reachable.
  static CLI::App& app = *new CLI::App{
      "pbdvr: robot programming by demonstration (J. Aleotti, 2006).\n"
      "Captures CyberGlove + FASTRAK sessions, learns trajectories, analyses grasps and\n"
      "fixtures, and regenerates the thesis report. 'pbdvr COMMAND --help' for each command.",
      "pbdvr"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(kVersion));
  cli::SetExamples(
      &app, {"pbdvr synth ch4-exp4 --seed 1 -o demos.csv", "pbdvr learn demos.csv -o learned"},
      "Exit status: 0 success, 1 bad input or problems found, 2 usage error.");
  // Global, and accepted after the command too (fallthrough): `pbdvr learn ... --threads 2`.
  // Applied as soon as it is parsed, before any command's callback runs.
  app.add_option_function<int>(
         "--threads", [](int n) { SetDefaultThreads(n); },
         "worker threads for the parallel stages (default 0: every core); results are "
         "byte-identical for any count")
      ->check(CLI::Range(0, 1024))
      ->trigger_on_parse();
  app.fallthrough();
  cli::SetCommandLine(argc, argv);
  cli::Context ctx;
  for (int i = 0; i < argc; ++i) ctx.argv_line += (i ? " " : "") + std::string(argv[i]);
  try {
    cli::AddGroupsFor(cli::CommandIn(argc, argv), app, ctx);
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "pbdvr: usage error: {}\n", e.what());
    return 2;
  } catch (const UsageError& e) {
    fmt::print(stderr, "pbdvr: usage error: {}\n", e.what());
    return 2;
  } catch (const Error& e) {
    fmt::print(stderr, "pbdvr: error: {}\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "pbdvr: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    // A library bug, not bad input: still one line and no half-written output.
    fmt::print(stderr, "pbdvr: internal error: {}\n", e.what());
    return 3;
  }
  return ctx.exit_code;
}
