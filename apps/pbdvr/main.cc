// pbdvr: robot programming by demonstration. The CLI is a table of command groups; each
// group lives in its own cmd_<group>.cc and only parses, builds Options, calls the library and
// prints a summary. Exit codes: 0 ok, 1 bad input or problems found, 2 usage error.

#include <cstdio>
#include <exception>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "cli_options.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/memory.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/version.h"

namespace pbdvr::cli {
#define PBDVR_GROUP(g) void AddCommands_##g(CLI::App& app, Context& ctx);
#include "pbdvr_command_groups.inc"
#undef PBDVR_GROUP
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
  cli::Context ctx;
  for (int i = 0; i < argc; ++i) ctx.argv_line += (i ? " " : "") + std::string(argv[i]);
#define PBDVR_GROUP(g) cli::AddCommands_##g(app, ctx);
#include "pbdvr_command_groups.inc"
#undef PBDVR_GROUP
  try {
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
