#include "pbdvr/core/options.h"

#include <gtest/gtest.h>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/core/error.h"

namespace pbdvr {
namespace {

struct Demo {
  int states = 10;
  double threshold_m = 0.05;
  bool verbose = false;
  std::string mode = "thesis";
  uint64_t random_seed = 1;
  void Describe(OptionRegistry& r, std::string_view s) {
    r.Add(s, "states", &states, "hidden states");
    r.Add(s, "threshold_m", &threshold_m, "merge threshold, m");
    r.Add(s, "verbose", &verbose, "talk");
    r.AddChoice(s, "mode", &mode, {"thesis", "discrete"}, "emission model");
    r.Add(s, "random_seed", &random_seed, "seed");
  }
};

TEST(Options, TomlAndFlagsSetTheSameFields) {
  Demo d;
  OptionRegistry r;
  d.Describe(r, "hmm");
  r.ApplyTomlText("[hmm]\nstates = 4\nthreshold_m = 0.25\nmode = \"discrete\"\n[other]\nx = 1\n",
                  "t.toml");
  EXPECT_EQ(d.states, 4);
  EXPECT_DOUBLE_EQ(d.threshold_m, 0.25);
  EXPECT_EQ(d.mode, "discrete");
  r.Set("hmm.states", "7", "flag");
  r.Set("hmm.verbose", "true", "flag");
  EXPECT_EQ(d.states, 7);
  EXPECT_TRUE(d.verbose);
  // The resolved config reads back to the same values.
  Demo e;
  OptionRegistry r2;
  e.Describe(r2, "hmm");
  r2.ApplyTomlText(r.ToToml(), "resolved");
  EXPECT_EQ(e.states, 7);
  EXPECT_EQ(e.mode, "discrete");
  EXPECT_TRUE(e.verbose);
  EXPECT_DOUBLE_EQ(e.threshold_m, 0.25);
}

TEST(Options, BadValuesAndUnknownKeysAreErrors) {
  Demo d;
  OptionRegistry r;
  d.Describe(r, "hmm");
  EXPECT_THROW(r.Set("hmm.states", "ten", "flag"), Error);
  EXPECT_THROW(r.Set("hmm.threshold_m", "nan", "flag"), Error);
  EXPECT_THROW(r.Set("hmm.mode", "other", "flag"), Error);
  EXPECT_THROW(r.Set("hmm.nope", "1", "flag"), Error);
  EXPECT_THROW(r.ApplyTomlText("[hmm]\nstatez = 3\n", "typo.toml"), Error);
  EXPECT_THROW(r.ApplyTomlText("[hmm\n", "broken.toml"), Error);
  EXPECT_THROW(r.ApplyTomlText("[hmm]\nstates = [1, 2]\n", "array.toml"), Error);
  EXPECT_EQ(r.Find("hmm.states")->default_text, "10");
  EXPECT_THROW(d.Describe(r, "hmm"), std::logic_error);  // registered twice
}

enum class Emission { kThesis, kDiscrete, kSpectra };
constexpr EnumName<Emission> kEmissionNames[] = {{Emission::kThesis, "thesis"},
                                                 {Emission::kDiscrete, "discrete"},
                                                 {Emission::kSpectra, "spectra"}};
std::string_view ToString(Emission e) { return NameOf(e, kEmissionNames); }

// The same choice as Demo::mode, held as an enum; kSpectra is not offered on the command line.
struct EnumDemo {
  Emission mode = Emission::kThesis;
  void Describe(OptionRegistry& r, std::string_view s) {
    r.AddEnum(s, "mode", &mode, std::span(kEmissionNames).first(2), "emission model");
  }
};

std::string ChoiceErrorOf(OptionRegistry& r, const std::string& key, const std::string& value) {
  try {
    r.Set(key, value, "flag");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// An enum choice looks exactly like the string choice it replaced: same type, choices,
// default text, resolved TOML and error message.
TEST(Options, EnumChoiceBehavesAsTheStringChoice) {
  Demo d;
  EnumDemo e;
  OptionRegistry rs, re;
  d.Describe(rs, "hmm");
  e.Describe(re, "hmm");
  const auto* fs = rs.Find("hmm.mode");
  const auto* fe = re.Find("hmm.mode");
  ASSERT_TRUE(fs && fe);
  EXPECT_EQ(fe->type, fs->type);
  EXPECT_EQ(fe->choices, fs->choices);
  EXPECT_EQ(fe->default_text, "\"thesis\"");
  EXPECT_EQ(fe->default_text, fs->default_text);
  EXPECT_EQ(ChoiceErrorOf(re, "hmm.mode", "spectra"), ChoiceErrorOf(rs, "hmm.mode", "spectra"));
  EXPECT_EQ(ChoiceErrorOf(re, "hmm.mode", "spectra"),
            "flag: option 'hmm.mode': 'spectra' is not one of thesis|discrete");
  EXPECT_EQ(e.mode, Emission::kThesis);  // unchanged by the bad value
  re.ApplyTomlText("[hmm]\nmode = \"discrete\"\n", "t.toml");
  EXPECT_EQ(e.mode, Emission::kDiscrete);
  EXPECT_EQ(fe->get(), "\"discrete\"");
  EXPECT_NE(re.ToToml().find("mode = \"discrete\""), std::string::npos);
  EnumDemo back;
  OptionRegistry rb;
  back.Describe(rb, "hmm");
  rb.ApplyTomlText(re.ToToml(), "resolved");
  EXPECT_EQ(back.mode, Emission::kDiscrete);
  e.mode = Emission::kSpectra;  // set in code: shown by its name although no flag takes it
  EXPECT_EQ(fe->get(), "\"spectra\"");
}

TEST(Options, EnumNamesBothWays) {
  for (const auto& [value, name] : kEmissionNames) {
    EXPECT_EQ(NameOf(value, kEmissionNames), name);
    EXPECT_EQ(FromName(name, kEmissionNames), value);
  }
  EXPECT_EQ(NameOf(static_cast<Emission>(7), kEmissionNames), "");
  EXPECT_FALSE(FromName("Thesis", kEmissionNames).has_value());
}

}  // namespace
}  // namespace pbdvr
