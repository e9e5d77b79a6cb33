// `pbdvr synth`: synthetic sessions for every thesis experiment. `pbdvr synth list` shows the
// generators of the registry; `pbdvr synth NAME --seed S -o OUT` runs one.

#include <algorithm>
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/core/error.h"
#include "pbdvr/synth/registry.h"

namespace pbdvr::cli {
namespace {

// A seed is a decimal integer 0 .. 2^64-1; anything else is a usage error (no silent wrap).
uint64_t ParseSeed(const std::string& text) {
  const bool digits =
      !text.empty() && text.size() <= 20 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (digits) {
    try {
      size_t used = 0;
      const unsigned long long v = std::stoull(text, &used);
      if (used == text.size()) return static_cast<uint64_t>(v);
    } catch (const std::exception&) {
      // out of range: reported below
    }
  }
  throw UsageError(fmt::format("--seed: '{}' is not an integer in 0..18446744073709551615", text));
}

void PrintList() {
  const auto& generators = synth::Generators();
  size_t name_w = 4, kind_w = 4;
  for (const auto& g : generators) {
    name_w = std::max(name_w, g.name.size());
    kind_w = std::max(kind_w, g.output_kind.size());
  }
  fmt::print("{:<{}}  {:<{}}  {}\n", "name", name_w, "kind", kind_w, "description");
  for (const auto& g : generators) {
    fmt::print("{:<{}}  {:<{}}  {}\n", g.name, name_w, g.output_kind, kind_w, g.description);
  }
}

}  // namespace

void AddCommands_synth(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "synth",
      "Synthetic sessions from the human motion and device models: 'pbdvr synth list' shows "
      "the generators, 'pbdvr synth NAME --seed S -o OUT' runs one");
  SetExamples(cmd, {"pbdvr synth list", "pbdvr synth ch4-exp1 --seed 1 -o a.db",
                    "pbdvr synth ch6-session --seed 3 --subject s07 -o s07.db",
                    "pbdvr synth cohort --subjects 5 --sessions-per-subject 4 --seed 1 -o study"});
  struct State {
    std::string name;
    std::string seed = "1";
    std::string out;
    bool overwrite = false;
    int subjects = 0, sessions_per_subject = 0;
    std::string from;
    std::string subject;
  };
  auto st = std::make_shared<State>();
  cmd->add_option("NAME", st->name, "generator name, or 'list' (also LIST)")->required();
  cmd->add_option("--seed", st->seed, "random seed (same seed, same bytes)")
      ->default_str("1")
      ->type_name("UINT");
  cmd->add_option("-o,--output", st->out, "output path (session file, folder or CSV)");
  cmd->add_flag("--overwrite", st->overwrite, "replace an existing output");
  cmd->add_option("--subjects", st->subjects, "study generators (cohort): number of subjects")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--sessions-per-subject", st->sessions_per_subject,
                  "study generators (cohort): sessions per subject")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--from", st->from,
                  "generators that measure a session (registration-pairs): that session")
      ->check(CLI::ExistingFile);
  cmd->add_option("--subject", st->subject,
                  "per-subject generators (ch6-session): the subject id of the session");
  cmd->callback([st] {
    if (st->name == "list" || st->name == "LIST") {
      PrintList();
      return;
    }
    // The library says only that a name is unknown; here it was typed: a usage error.
    RequireValid(synth::CheckGeneratorName(st->name));
    const synth::Generator& generator = synth::FindGenerator(st->name);
    synth::GeneratorRequest request;
    request.random_seed = ParseSeed(st->seed);
    if (st->out.empty()) throw UsageError("synth " + st->name + ": -o OUT is required");
    request.out = st->out;
    request.overwrite = st->overwrite;
    if ((st->subjects || st->sessions_per_subject) && !generator.sized) {
      throw UsageError("synth " + st->name +
                       ": --subjects / --sessions-per-subject apply to study generators only");
    }
    if (!st->from.empty() && !generator.needs_session) {
      throw UsageError("synth " + st->name + ": --from applies to registration-pairs only");
    }
    request.from = st->from;
    if (!st->subject.empty() && !generator.per_subject) {
      throw UsageError("synth " + st->name + ": --subject applies to per-subject generators only");
    }
    request.subject = st->subject;
    request.subjects = st->subjects;
    request.sessions_per_subject = st->sessions_per_subject;
    if (!request.overwrite && std::filesystem::exists(request.out)) {
      Fail("{}: already exists (use --overwrite to replace it)", request.out);
    }
    // What the generator would refuse in the fields typed here (--subjects, --from).
    RequireValid(synth::CheckRequest(generator, request));
    fmt::print("{}\n", generator.run(request));
  });
  (void)ctx;
}

}  // namespace pbdvr::cli
