#include "pbdvr/core/options.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/core/error.h"

namespace pbdvr {
namespace {

enum class Emission { kThesis, kDiscrete, kSpectra };
constexpr EnumName<Emission> kEmissionNames[] = {{Emission::kThesis, "thesis"},
                                                 {Emission::kDiscrete, "discrete"},
                                                 {Emission::kSpectra, "spectra"}};
std::string_view ToString(Emission e) { return NameOf(e, kEmissionNames); }

// kSpectra is not offered on the command line.
struct Demo {
  int states = 10;
  double threshold_m = 0.05;
  bool verbose = false;
  Emission mode = Emission::kThesis;
  uint64_t random_seed = 1;
  void Describe(OptionRegistry& r, std::string_view s) {
    r.Add(s, "states", &states, "hidden states");
    r.Add(s, "threshold_m", &threshold_m, "merge threshold, m");
    r.Add(s, "verbose", &verbose, "talk");
    r.AddEnum(s, "mode", &mode, std::span(kEmissionNames).first(2), "emission model");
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
  EXPECT_EQ(d.mode, Emission::kDiscrete);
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
  EXPECT_EQ(e.mode, Emission::kDiscrete);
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

std::string ChoiceErrorOf(OptionRegistry& r, const std::string& key, const std::string& value) {
  try {
    r.Set(key, value, "flag");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// A choice's field: type, choices, default text, error, resolved TOML and back.
TEST(Options, EnumChoice) {
  Demo e;
  OptionRegistry re;
  e.Describe(re, "hmm");
  const auto* fe = re.Find("hmm.mode");
  ASSERT_TRUE(fe);
  EXPECT_EQ(fe->type, "choice");
  EXPECT_EQ(fe->choices, (std::vector<std::string>{"thesis", "discrete"}));
  EXPECT_EQ(fe->default_text, "\"thesis\"");
  EXPECT_EQ(ChoiceErrorOf(re, "hmm.mode", "spectra"),
            "flag: option 'hmm.mode': 'spectra' is not one of thesis|discrete");
  EXPECT_EQ(e.mode, Emission::kThesis);  // unchanged by the bad value
  re.ApplyTomlText("[hmm]\nmode = \"discrete\"\n", "t.toml");
  EXPECT_EQ(e.mode, Emission::kDiscrete);
  EXPECT_EQ(fe->get(), "\"discrete\"");
  EXPECT_NE(re.ToToml().find("mode = \"discrete\""), std::string::npos);
  Demo back;
  OptionRegistry rb;
  back.Describe(rb, "hmm");
  rb.ApplyTomlText(re.ToToml(), "resolved");
  EXPECT_EQ(back.mode, Emission::kDiscrete);
  e.mode = Emission::kSpectra;  // set in code: shown by its name although no flag takes it
  EXPECT_EQ(fe->get(), "\"spectra\"");
}

std::string TomlErrorOf(OptionRegistry& r, const std::string& text) {
  try {
    r.ApplyTomlText(text, "old.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// An old key or choice value is a one-line error naming the new one, in a TOML file and in
// Set(); the old key is in no --help (fields) and no resolved config.
TEST(Options, RenamedKeysAndValuesNameTheNewOnes) {
  Demo d;
  OptionRegistry r;
  d.Describe(r, "hmm");
  r.Renamed("hmm", "seed", "random_seed");
  r.RenamedValue("hmm.mode", "bayes", "discrete");
  EXPECT_EQ(ChoiceErrorOf(r, "hmm.seed", "3"),
            "flag: option 'hmm.seed' was renamed 'hmm.random_seed'");
  EXPECT_EQ(TomlErrorOf(r, "[hmm]\nseed = 3\n"),
            "old.toml: [hmm] 'seed' was renamed 'random_seed'");
  EXPECT_EQ(ChoiceErrorOf(r, "hmm.mode", "bayes"),
            "flag: option 'hmm.mode': 'bayes' was renamed 'discrete'");
  EXPECT_EQ(TomlErrorOf(r, "[hmm]\nmode = \"bayes\"\n"),
            "old.toml: option 'hmm.mode': 'bayes' was renamed 'discrete'");
  EXPECT_EQ(d.random_seed, 1u);
  EXPECT_EQ(d.mode, Emission::kThesis);
  EXPECT_EQ(ChoiceErrorOf(r, "hmm.mode", "other"),
            "flag: option 'hmm.mode': 'other' is not one of thesis|discrete");
  r.Set("hmm.mode", "discrete", "flag");  // the new names still work
  r.Set("hmm.random_seed", "3", "flag");
  EXPECT_EQ(d.mode, Emission::kDiscrete);
  EXPECT_EQ(d.random_seed, 3u);
  EXPECT_EQ(r.Find("hmm.seed"), nullptr);
  EXPECT_EQ(r.ToToml().find("\nseed"), std::string::npos);
  ASSERT_EQ(r.renamed().size(), 1u);
  EXPECT_EQ(r.renamed()[0].old_key, "hmm.seed");
  EXPECT_THROW(r.Renamed("hmm", "x", "no_such_key"), std::logic_error);
  EXPECT_THROW(r.Renamed("hmm", "states", "random_seed"), std::logic_error);
  EXPECT_THROW(r.RenamedValue("hmm.states", "a", "b"), std::logic_error);  // not a choice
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
