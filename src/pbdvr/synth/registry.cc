// Every generator of `pbdvr synth`. Each source file of this module that defines generators
// exposes one function returning them; list it here with two lines (declaration and add).

#include "pbdvr/synth/registry.h"

#include "pbdvr/core/error.h"

namespace pbdvr::synth {

// Generator lists, one per file (defined in generic_*.cc and ch<N>_*.cc), in thesis order.
std::vector<Generator> ReachGenerators();         // generic_reach.cc
std::vector<Generator> Ch3AssemblyGenerators();   // ch3_assembly.cc
std::vector<Generator> Ch3MobileGenerators();     // ch3_mobile.cc
std::vector<Generator> Ch4Exp1Generators();       // generic_ch4_exp1.cc
std::vector<Generator> Ch4NurbsGenerators();      // ch4_nurbs.cc
std::vector<Generator> Ch4LearningGenerators();   // ch4_learning.cc
std::vector<Generator> Ch5GraspGenerators();      // ch5_grasp.cc
std::vector<Generator> Ch6FixturesGenerators();   // ch6_fixtures.cc
std::vector<Generator> Ch6DevicesGenerators();    // ch6_devices.cc
std::vector<Generator> CohortGenerators();        // cohort.cc
std::vector<Generator> RegistrationGenerators();  // registration_pairs.cc

const std::vector<Generator>& Generators() {
  static const std::vector<Generator> all = [] {
    std::vector<Generator> g;
    auto add = [&g](std::vector<Generator> v) { g.insert(g.end(), v.begin(), v.end()); };
    add(ReachGenerators());
    add(Ch3AssemblyGenerators());
    add(Ch3MobileGenerators());
    add(Ch4Exp1Generators());
    add(Ch4NurbsGenerators());
    add(Ch4LearningGenerators());
    add(Ch5GraspGenerators());
    add(Ch6FixturesGenerators());
    add(Ch6DevicesGenerators());
    add(CohortGenerators());
    add(RegistrationGenerators());
    return g;
  }();
  return all;
}

std::string CheckGeneratorName(const std::string& name) {
  std::string names;
  for (const auto& g : Generators()) {
    if (g.name == name) return {};
    names += (names.empty() ? "" : ", ") + g.name;
  }
  return "unknown generator '" + name + "' (available: " + names + ")";
}

const Generator& FindGenerator(const std::string& name) {
  for (const auto& g : Generators()) {
    if (g.name == name) return g;
  }
  throw Error(CheckGeneratorName(name));
}

std::string CheckRequest(const Generator& generator, const GeneratorRequest& request) {
  return generator.check ? generator.check(request) : std::string();
}

}  // namespace pbdvr::synth
