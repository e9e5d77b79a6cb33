// End-to-end tests of `pbdvr fixtures trials|analyze|fitts` and the ch6 generators.

#include <gtest/gtest.h>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

const std::string kThesis = std::string(PBDVR_SOURCE_DIR) + "/datasets/thesis/";
const char* kHeader = "experiment,subject,id,fixture,attempt,success,time_s\n";

void ExpectOneLineErrorWithoutNan(const RunResult& r, int code, const std::string& needle) {
  ExpectOneLineError(r, code, needle);
  // The message may quote a bad input value ('nan'); it must not print a computed NaN.
  EXPECT_EQ(r.err.find(" = nan"), std::string::npos);
}

TEST(FixturesCli, FittsFromThesisMeansGivesTable68) {
  TempDir tmp;
  const auto r = RunPbdvr({"fixtures", "fitts", kThesis + "ch6_table6_2_exp1_times.csv", "--max-id",
                           "6.81", "-o", tmp.Path("fitts.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = ReadText(tmp.Path("fitts.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "experiment,fixture,measure,b,a,r2,n");
  // Thesis table 6.8, experiment 1, vibration: b = 2.5, a = -8.97, r2 = 0.83 (our 2.5, -8.95).
  EXPECT_NE(csv.find("1,vibration,mean_time,2.5"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",3\n"), std::string::npos);
}

TEST(FixturesCli, SynthAnalyzeFittsChain) {
  TempDir tmp;
  auto r = RunPbdvr({"synth", "ch6-exp2", "--seed", "3", "-o", tmp.Path("trials.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string trials = ReadText(tmp.Path("trials.csv"));
  EXPECT_EQ(trials.substr(0, trials.find('\n') + 1), kHeader);
  r = RunPbdvr({"fixtures", "analyze", tmp.Path("trials.csv"), "-o", tmp.Path("out")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"anova.csv", "cells.csv", "summary.csv", "improvement.csv",
                        "best_fixture.csv", "completion_times_exp2.md", "completion_times_exp2.tex",
                        "error_rates_exp2.csv", "config.toml"}) {
    EXPECT_TRUE(Exists(tmp.Path(std::string("out/") + f))) << f;
  }
  const std::string anova = ReadText(tmp.Path("out/anova.csv"));
  EXPECT_EQ(anova.substr(0, anova.find('\n')), "experiment,id,measure,F,df1,df2,p");
  EXPECT_EQ(anova.find("nan"), std::string::npos);
  r = RunPbdvr({"fixtures", "fitts", tmp.Path("out/summary.csv"), "-o", tmp.Path("f1.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"fixtures", "fitts", tmp.Path("trials.csv"), "-o", tmp.Path("f2.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The summary written by analyze and the trials give the same regressions.
  EXPECT_EQ(ReadText(tmp.Path("f1.csv")), ReadText(tmp.Path("f2.csv")));
  // Deterministic given the seed.
  r = RunPbdvr({"synth", "ch6-exp2", "--seed", "3", "-o", tmp.Path("again.csv")});
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(ReadText(tmp.Path("again.csv")), trials);
}

TEST(FixturesCli, TrialsFromSynthSession) {
  TempDir tmp;
  auto r = RunPbdvr({"synth", "ch6-session", "--seed", "1", "-o", tmp.Path("s.db")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"fixtures", "trials", tmp.Path("s.db"), "-o", tmp.Path("t.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string t = ReadText(tmp.Path("t.csv"));
  EXPECT_EQ(t.substr(0, t.find('\n') + 1), kHeader);
  EXPECT_NE(t.find("1,e1s01,5.81,"), std::string::npos);
  EXPECT_NE(t.find("1,e1s01,6.23,"), std::string::npos);
  r = RunPbdvr({"fixtures", "analyze", tmp.Path("t.csv"), "-o", tmp.Path("a")});
  EXPECT_EQ(r.exit_code, 0) << r.err;  // one subject: SDs are empty cells, not NaN
  EXPECT_EQ(ReadText(tmp.Path("a/completion_times_exp1.md")).find("nan"), std::string::npos);
}

TEST(FixturesCli, TwoSessionsOfOneSubjectNameTheSessions) {
  TempDir tmp;
  for (const char* seed : {"1", "2"}) {
    const auto r = RunPbdvr(
        {"synth", "ch6-session", "--seed", seed, "-o", tmp.Path(std::string("s") + seed + ".db")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto r = RunPbdvr(
      {"fixtures", "trials", tmp.Path("s1.db"), tmp.Path("s2.db"), "-o", tmp.Path("t.csv")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("s1.db and "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("s2.db both hold subject 'e1s01'"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(tmp.Path("t.csv")));
}

// `synth ch6-session --subject` names the session's subject: two subjects, one trials file.
TEST(FixturesCli, SessionsOfTwoSubjectsMakeOneTrialsFile) {
  TempDir tmp;
  for (const char* subject : {"s01", "s02"}) {
    const auto r = RunPbdvr({"synth", "ch6-session", "--seed", subject[2] == '1' ? "1" : "2",
                             "--subject", subject, "-o", tmp.Path(std::string(subject) + ".db")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find(std::string("subject ") + subject), std::string::npos) << r.out;
  }
  const auto r = RunPbdvr(
      {"fixtures", "trials", tmp.Path("s01.db"), tmp.Path("s02.db"), "-o", tmp.Path("t.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string trials = ReadText(tmp.Path("t.csv"));
  EXPECT_NE(trials.find(",s01,"), std::string::npos) << trials.substr(0, 300);
  EXPECT_NE(trials.find(",s02,"), std::string::npos) << trials.substr(0, 300);
  // Only per-subject generators take it.
  EXPECT_EQ(RunPbdvr({"synth", "ch4-exp1", "--subject", "s01", "-o", tmp.Path("a.db")}).exit_code,
            2);
  EXPECT_FALSE(Exists(tmp.Path("a.db")));
}

TEST(FixturesCli, BadInputOneLineNoOutput) {
  TempDir tmp;
  struct Case {
    std::string body, needle;
  };
  const std::vector<Case> cases = {
      {"1,s,5.81,none,1,1,-3\n", "time_s"},
      {"1,s,5.81,laser,1,1,3\n", "unknown fixture"},
      {"1,s,5.81,none,1,1,nan\n", "time_s"},
      {"1,s,5.81,none,1,1\n", "in.csv"},
      {"", "no trials"},
      {"1,s,5.81,none,2,1,3\n", "attempt"},
  };
  for (const auto& c : cases) {
    WriteText(tmp.Path("in.csv"), kHeader + c.body);
    ExpectOneLineErrorWithoutNan(
        RunPbdvr({"fixtures", "analyze", tmp.Path("in.csv"), "-o", tmp.Path("o")}), 1, c.needle);
    ExpectOneLineErrorWithoutNan(
        RunPbdvr({"fixtures", "fitts", tmp.Path("in.csv"), "-o", tmp.Path("f.csv")}), 1, c.needle);
  }
  WriteText(tmp.Path("in.csv"), "experiment,subject,id\n1,s,5\n");
  ExpectOneLineErrorWithoutNan(
      RunPbdvr({"fixtures", "analyze", tmp.Path("in.csv"), "-o", tmp.Path("o")}), 1, "fixture");
  ExpectOneLineErrorWithoutNan(
      RunPbdvr({"fixtures", "fitts", tmp.Path("in.csv"), "-o", tmp.Path("f.csv")}), 1,
      "summary CSV");
  WriteText(tmp.Path("in.csv"), "experiment,fixture,id,mean_time,total_time\n1,none,5.81,-1,2\n");
  ExpectOneLineErrorWithoutNan(
      RunPbdvr({"fixtures", "fitts", tmp.Path("in.csv"), "-o", tmp.Path("f.csv")}), 1, "mean_time");
  WriteText(tmp.Path("bad.db"), "this is not a session");
  ExpectOneLineErrorWithoutNan(
      RunPbdvr({"fixtures", "trials", tmp.Path("bad.db"), "-o", tmp.Path("t.csv")}), 1, "bad.db");
  ExpectOneLineErrorWithoutNan(
      RunPbdvr({"fixtures", "fitts", kThesis + "ch6_table6_2_exp1_times.csv", "--max-id=-2", "-o",
                tmp.Path("f.csv")}),
      2, "max_id");
  EXPECT_EQ(ListDir(tmp.dir()), (std::vector<std::string>{"bad.db", "in.csv"}));
}

TEST(FixturesCli, UsageErrors) {
  EXPECT_EQ(RunPbdvr({"fixtures", "analyze"}).exit_code, 2);
  EXPECT_EQ(RunPbdvr({"fixtures", "fitts", "x.csv"}).exit_code, 2);
}

}  // namespace
}  // namespace pbdvr::testing
