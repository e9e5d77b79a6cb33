#pragma once
// The registry of synthetic-data generators behind `pbdvr synth`. Each thesis experiment that
// needs data has one generator; chapters add theirs in registry.cc (one line each).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pbdvr::synth {

struct GeneratorRequest {
  uint64_t random_seed = 1;  // --seed
  std::string out;           // a session file, a folder, or a CSV, as the generator says
  bool overwrite = false;    // replace an existing output
  // Study generators only (Generator::sized): 0 = the generator's default.
  int subjects = 0;              // --subjects N
  int sessions_per_subject = 0;  // --sessions-per-subject K
  // Generators that measure an existing session (Generator::needs_session): --from SESSION.
  std::string from;
  // Per-subject generators only (Generator::per_subject): the subject id written to the
  // session's meta; empty = the generator's default.
  std::string subject;  // --subject ID
};

struct Generator {
  std::string name;         // "ch4-exp1"
  std::string output_kind;  // "session", "folder", "csv"
  std::string description;  // one line for `pbdvr synth LIST`
  // Writes the output atomically (temp then rename); returns a one-line summary.
  std::function<std::string(const GeneratorRequest&)> run;
  bool sized = false;          // takes --subjects / --sessions-per-subject (a whole study)
  bool per_subject = false;    // takes --subject (one subject's session)
  bool needs_session = false;  // takes --from SESSION (measures that session's set-up)
  // Empty, or what is wrong with the request's fields, found before any work; run() throws
  // the same text as a pbdvr::Error. The CLI reports it as a usage error (the fields were
  // typed there). Unset: nothing to check.
  std::function<std::string(const GeneratorRequest&)> check = nullptr;
};

const std::vector<Generator>& Generators();
// Throws pbdvr::Error listing the known names when `name` is unknown.
const Generator& FindGenerator(const std::string& name);
// Empty when `name` is a generator, else FindGenerator's message.
std::string CheckGeneratorName(const std::string& name);
// generator.check(request), or empty when the generator has no check.
std::string CheckRequest(const Generator& generator, const GeneratorRequest& request);

}  // namespace pbdvr::synth
