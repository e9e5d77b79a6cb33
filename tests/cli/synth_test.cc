// End-to-end: `pbdvr synth list|NAME`, its exit codes and that failures leave nothing behind.

#include <gtest/gtest.h>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

TEST(SynthCli, ListShowsEveryGenerator) {
  for (const std::string word : {"list", "LIST"}) {
    const auto r = RunPbdvr({"synth", word});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("reach"), std::string::npos);
    EXPECT_NE(r.out.find("ch4-exp1"), std::string::npos);
    EXPECT_NE(r.out.find("session"), std::string::npos);
    EXPECT_NE(r.out.find("50 Hz"), std::string::npos);
    EXPECT_TRUE(r.err.empty());
  }
}

TEST(SynthCli, WritesASessionAndIsDeterministic) {
  TempDir tmp;
  const auto a = RunPbdvr({"synth", "ch4-exp1", "--seed", "3", "-o", tmp.Path("a.db")});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(CountLines(a.out), 1);
  EXPECT_NE(a.out.find("a.db"), std::string::npos);
  const auto b = RunPbdvr({"synth", "ch4-exp1", "--seed", "3", "-o", tmp.Path("b.db")});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(ReadText(tmp.Path("a.db")), ReadText(tmp.Path("b.db")));
  const auto c = RunPbdvr({"synth", "ch4-exp1", "--seed", "4", "-o", tmp.Path("c.db")});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(ReadText(tmp.Path("a.db")), ReadText(tmp.Path("c.db")));
  EXPECT_EQ(ListDir(tmp.dir()), (std::vector<std::string>{"a.db", "b.db", "c.db"}));
}

TEST(SynthCli, UnknownGeneratorIsAUsageError) {
  TempDir tmp;
  const auto r = RunPbdvr({"synth", "ch9-nothing", "-o", tmp.Path("x.db")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("ch9-nothing"), std::string::npos);
  EXPECT_NE(r.err.find("reach"), std::string::npos);  // lists the names
  EXPECT_NE(r.err.find("ch4-exp1"), std::string::npos);
  EXPECT_TRUE(ListDir(tmp.dir()).empty());
}

TEST(SynthCli, ExistingOutputNeedsOverwrite) {
  TempDir tmp;
  const std::string out = tmp.Path("exists.db");
  WriteText(out, "keep me");
  const auto r = RunPbdvr({"synth", "reach", "--seed", "1", "-o", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("exists.db"), std::string::npos);
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos);
  EXPECT_EQ(ReadText(out), "keep me");
  EXPECT_EQ(ListDir(tmp.dir()), std::vector<std::string>{"exists.db"});
  const auto ok = RunPbdvr({"synth", "reach", "--seed", "1", "-o", out, "--overwrite"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ReadText(out), "keep me");
  EXPECT_EQ(ListDir(tmp.dir()), std::vector<std::string>{"exists.db"});
}

TEST(SynthCli, BadSeedIsAUsageError) {
  TempDir tmp;
  for (const std::string seed : {"abc", "-1", "1.5", "", "18446744073709551616", "12x", "nan"}) {
    const auto r = RunPbdvr({"synth", "ch4-exp1", "--seed", seed, "-o", tmp.Path("s.db")});
    EXPECT_EQ(r.exit_code, 2) << "seed '" << seed << "': " << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_TRUE(ListDir(tmp.dir()).empty()) << seed;
  }
  const auto big =
      RunPbdvr({"synth", "ch4-exp1", "--seed", "18446744073709551615", "-o", tmp.Path("big.db")});
  EXPECT_EQ(big.exit_code, 0) << big.err;
}

TEST(SynthCli, MissingArguments) {
  TempDir tmp;
  const auto no_name = RunPbdvr({"synth"});
  EXPECT_EQ(no_name.exit_code, 2);
  const auto no_out = RunPbdvr({"synth", "reach"});
  EXPECT_EQ(no_out.exit_code, 2);
  EXPECT_EQ(CountLines(no_out.err), 1) << no_out.err;
  // An output folder that cannot be created: one line, exit 1, nothing left.
  WriteText(tmp.Path("file"), "x");
  const auto bad_dir = RunPbdvr({"synth", "reach", "-o", tmp.Path("file") + "/sub/r.db"});
  EXPECT_EQ(bad_dir.exit_code, 1) << bad_dir.err;
  EXPECT_EQ(CountLines(bad_dir.err), 1) << bad_dir.err;
  EXPECT_EQ(ListDir(tmp.dir()), std::vector<std::string>{"file"});
}

// The generators throw a plain pbdvr::Error for these (issue 17); typed on the command line,
// they stay usage errors with the library's words.
TEST(SynthCli, RequestProblemsAreUsageErrors) {
  TempDir tmp;
  const auto big = RunPbdvr({"synth", "cohort", "--subjects", "100001", "-o", tmp.Path("c")});
  EXPECT_EQ(big.exit_code, 2) << big.err;
  EXPECT_EQ(big.err, "pbdvr: usage error: cohort.subjects must be in 1..100000\n");
  const auto no_from = RunPbdvr({"synth", "registration-pairs", "-o", tmp.Path("p.csv")});
  EXPECT_EQ(no_from.exit_code, 2) << no_from.err;
  EXPECT_EQ(no_from.err,
            "pbdvr: usage error: synth registration-pairs: --from SESSION is needed\n");
  EXPECT_TRUE(ListDir(tmp.dir()).empty());
}

}  // namespace
}  // namespace pbdvr::testing
