#include "pbdvr/core/options.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace pbdvr
