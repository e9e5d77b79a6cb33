// End-to-end: pbdvr info / validate / import / export / run on good and bad inputs.

#include <algorithm>

#include <gtest/gtest.h>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

const char* kDemos =
    "demo,t,x,y,z\n0,0,0,0,0\n0,0.1,0.1,0,0\n0,0.2,0.2,0.1,0\n"
    "1,0,0,0,0\n1,0.1,0.1,0.05,0\n1,0.2,0.2,0.1,0.01\n";

TEST(SessionCli, ImportInfoValidateExportRoundTrip) {
  TempDir d;
  WriteText(d.Path("demos.csv"), kDemos);
  auto r = RunPbdvr({"import", d.Path("demos.csv"), "-o", d.Path("a.db")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"info", d.Path("a.db")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("events     4 (grasp 2, release 2)"), std::string::npos) << r.out;
  r = RunPbdvr({"validate", d.Path("a.db")});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  r = RunPbdvr({"export", d.Path("a.db"), "--what", "demos", "-o", d.Path("b.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadText(d.Path("b.csv")), kDemos);
  for (const char* what : {"tracker", "events", "glove"}) {
    r = RunPbdvr(
        {"export", d.Path("a.db"), "--what", what, "-o", d.Path(std::string(what) + ".csv")});
    EXPECT_EQ(r.exit_code, 0) << what << ": " << r.err;
  }
  r = RunPbdvr({"import", d.Path("tracker.csv"), d.Path("events.csv"), "-o", d.Path("c.db")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunPbdvr({"export", d.Path("c.db"), "--what", "tracker", "-o", d.Path("tracker2.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadText(d.Path("tracker2.csv")), ReadText(d.Path("tracker.csv")));
}

TEST(SessionCli, ImportWithoutTimeUsesRate) {
  TempDir d;
  WriteText(d.Path("n.csv"), "demo,x,y,z,vx,vy,vz\n0,0,0,0,1,1,1\n0,1,0,0,1,1,1\n0,2,0,0,1,1,1\n");
  ASSERT_EQ(
      RunPbdvr({"import", d.Path("n.csv"), "--rate-hz", "50", "-o", d.Path("n.db")}).exit_code, 0);
  ASSERT_EQ(
      RunPbdvr({"export", d.Path("n.db"), "--what", "demos", "-o", d.Path("o.csv")}).exit_code, 0);
  EXPECT_EQ(ReadText(d.Path("o.csv")), "demo,t,x,y,z\n0,0,0,0,0\n0,0.02,1,0,0\n0,0.04,2,0,0\n");
}

TEST(SessionCli, BadCsvInputsFailCleanly) {
  const std::pair<const char*, const char*> cases[] = {
      {"", "empty file"},
      {"demo,t,x,y,z\n", "no rows"},
      {"demo,t,x,y\n0,0,0,0\n", "missing column 'z'"},
      {"demo,t,x,q,z\n0,0,0,0,0\n", "missing column 'y'"},
      {"demo,t,x,y,z\n0,0,0,NaN,0\n", "not a finite number"},
      {"demo,t,x,y,z\n0,0,0,0,Inf\n", "not a finite number"},
      {"demo,t,x,y,z\n0,0,0,0,0\n0,0.1,1,1", "fields"},
      {"demo,t,x,y,z\n0,0.2,0,0,0\n0,0.1,1,1,1\n", "does not increase"},
      {"demo,t,x,y,z\n0,0.2,0,0,0\n0,0.2,1,1,1\n", "does not increase"},
      {"hello world\n", "no rows"},
      {"hello,world\n1,2\n", "unrecognised CSV"},
  };
  for (const auto& [text, word] : cases) {
    TempDir d;
    WriteText(d.Path("in.csv"), text);
    const auto r = RunPbdvr({"import", d.Path("in.csv"), "-o", d.Path("out.db")});
    SCOPED_TRACE(text);
    ExpectOneLineError(r, 1, word);
    EXPECT_NE(r.err.find("in.csv"), std::string::npos) << r.err;
    EXPECT_EQ(ListDir(d.dir()), std::vector<std::string>{"in.csv"}) << "output left behind";
  }
}

TEST(SessionCli, BadSessionFilesFailCleanly) {
  TempDir d;
  WriteText(d.Path("text.db"), "demo,t,x,y,z\n");
  WriteText(d.Path("empty.db"), "");
  WriteText(d.Path("demos.csv"), kDemos);
  ASSERT_EQ(RunPbdvr({"import", d.Path("demos.csv"), "-o", d.Path("good.db")}).exit_code, 0);
  // Truncated copy of a real session.
  const std::string good = ReadText(d.Path("good.db"));
  WriteText(d.Path("cut.db"), good.substr(0, good.size() / 2));
  for (const char* name : {"text.db", "empty.db", "missing.db", "cut.db"}) {
    SCOPED_TRACE(name);
    ExpectOneLineError(RunPbdvr({"info", d.Path(name)}), 1, name);
    const auto v = RunPbdvr({"validate", d.Path(name)});
    EXPECT_EQ(v.exit_code, 1) << v.out;
    const auto e = RunPbdvr({"export", d.Path(name), "--what", "demos", "-o", d.Path("x.csv")});
    ExpectOneLineError(e, 1, name);
    EXPECT_FALSE(Exists(d.Path("x.csv")));
  }
}

TEST(SessionCli, UsageErrorsExitTwo) {
  TempDir d;
  WriteText(d.Path("demos.csv"), kDemos);
  ASSERT_EQ(RunPbdvr({"import", d.Path("demos.csv"), "-o", d.Path("a.db")}).exit_code, 0);
  ExpectOneLineError(RunPbdvr({"export", d.Path("a.db"), "--what", "nope", "-o", d.Path("x")}), 2,
                     "--what");
  EXPECT_EQ(RunPbdvr({}).exit_code, 2);
  EXPECT_EQ(RunPbdvr({"no-such-command"}).exit_code, 2);
  EXPECT_EQ(RunPbdvr({"--help"}).exit_code, 0);
  EXPECT_EQ(RunPbdvr({"import", "--help"}).exit_code, 0);
  ExpectOneLineError(RunPbdvr({"validate", d.Path("a.db"), "--validate.max_gap_s", "abc"}), 2,
                     "max_gap_s");
  // Existing output is refused without --overwrite, and kept intact.
  const auto r = RunPbdvr({"import", d.Path("demos.csv"), "-o", d.Path("a.db")});
  ExpectOneLineError(r, 1, "already exists");
  EXPECT_EQ(RunPbdvr({"info", d.Path("a.db")}).exit_code, 0);
  EXPECT_EQ(
      RunPbdvr({"import", d.Path("demos.csv"), "-o", d.Path("a.db"), "--overwrite"}).exit_code, 0);
}

TEST(SessionCli, RunExecutesStepsIntoOneFolder) {
  TempDir d;
  WriteText(d.Path("demos.csv"), kDemos);
  WriteText(d.Path("exp.toml"),
            "[experiment]\nname = \"t\"\nsteps = [\n  \"import " + d.Path("demos.csv") +
                " -o {out}/a.db\",\n  \"validate {out}/a.db --config {config}\",\n]\n"
                "[validate]\nmax_gap_s = 0.5\n");
  auto r = RunPbdvr({"run", d.Path("exp.toml"), "-o", d.Path("out")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Exists(d.Path("out/a.db")));
  EXPECT_TRUE(Exists(d.Path("out/run.json")));
  EXPECT_TRUE(Exists(d.Path("out/experiment.toml")));
  // A failing step leaves nothing behind.
  WriteText(d.Path("bad.toml"),
            "[experiment]\nsteps = [\"import " + d.Path("missing.csv") + " -o {out}/a.db\"]\n");
  r = RunPbdvr({"run", d.Path("bad.toml"), "-o", d.Path("out2")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_FALSE(Exists(d.Path("out2")));
  // Unknown keys in a known section are errors (typos do not pass silently).
  WriteText(d.Path("typo.toml"), "[validate]\nmax_gap = 0.5\n");
  ExpectOneLineError(RunPbdvr({"validate", d.Path("out/a.db"), "--config", d.Path("typo.toml")}), 1,
                     "max_gap");
}

}  // namespace
}  // namespace pbdvr::testing
