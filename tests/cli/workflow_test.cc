// End-to-end: `pbdvr synth cohort`, `pbdvr workflow init|inspect|tables|compare` (the commands
// workflow/Snakefile calls besides the stage commands). The Snakemake runs themselves are in
// tests/workflow/run.sh.

#include <filesystem>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "pbdvr/core/csv.h"

namespace pbdvr::testing {
namespace {

namespace fs = std::filesystem;

void Ok(const RunResult& r) { ASSERT_EQ(r.exit_code, 0) << r.out << r.err; }

std::string Cohort(const TempDir& tmp, int subjects, int sessions) {
  const std::string dir = tmp.Path("cohort");
  Ok(RunPbdvr({"synth", "cohort", "--subjects", std::to_string(subjects), "--sessions-per-subject",
               std::to_string(sessions), "--seed", "2", "-o", dir}));
  return dir;
}

TEST(WorkflowCli, CohortIsDeterministicAndSizesAreForStudiesOnly) {
  TempDir tmp;
  const std::string a = Cohort(tmp, 3, 1);
  const std::string b = tmp.Path("b");
  Ok(RunPbdvr({"synth", "cohort", "--subjects", "3", "--sessions-per-subject", "1", "--seed", "2",
               "-o", b}));
  for (const auto& f : {"manifest.csv", "sessions/s01_1_routes.db", "sessions/s02_1_grasps.db",
                        "sessions/s03_1_fixtures.db"}) {
    EXPECT_EQ(ReadText(a + "/" + f), ReadText(b + "/" + f)) << f;
  }
  const auto r = RunPbdvr({"synth", "ch4-exp1", "--subjects", "3", "-o", tmp.Path("x.db")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_FALSE(Exists(tmp.Path("x.db")));
}

TEST(WorkflowCli, InspectAgreesWithExportAndRefusesBadSessions) {
  TempDir tmp;
  Ok(RunPbdvr({"synth", "ch4-exp1", "--seed", "1", "-o", tmp.Path("a.db")}));
  Ok(RunPbdvr({"workflow", "inspect", tmp.Path("a.db"), "-o", tmp.Path("a.json")}));
  const auto j = nlohmann::json::parse(ReadText(tmp.Path("a.json")));
  EXPECT_TRUE(j["valid"].get<bool>());
  EXPECT_EQ(j["kind"], "routes");
  Ok(RunPbdvr({"export", tmp.Path("a.db"), "--what", "events", "-o", tmp.Path("e.csv")}));
  const CsvTable events = ReadCsv(tmp.Path("e.csv"));
  int total = 0;
  for (const auto& [kind, n] : j["events"].items()) total += n.get<int>();
  EXPECT_EQ(static_cast<size_t>(total), events.num_rows());
  Ok(RunPbdvr({"export", tmp.Path("a.db"), "--what", "tracker", "-o", tmp.Path("t.csv")}));
  int64_t tracker = 0;
  for (const auto& d : j["devices"]) {
    if (d["kind"] == "tracker") tracker += d["samples"].get<int64_t>();
  }
  EXPECT_EQ(static_cast<size_t>(tracker), ReadCsv(tmp.Path("t.csv")).num_rows());

  // Not a session, and a session with a 2 s hole in its tracker stream: one line, no output.
  WriteText(tmp.Path("junk.db"), "not sqlite");
  WriteText(tmp.Path("gap.csv"), "demo,t,x,y,z\n1,0,0,0,0\n1,0.1,0.01,0,0\n1,2.1,0.02,0,0\n");
  Ok(RunPbdvr({"import", tmp.Path("gap.csv"), "-o", tmp.Path("gap.db")}));
  for (const std::string bad : {"junk.db", "gap.db"}) {
    const auto r = RunPbdvr({"workflow", "inspect", tmp.Path(bad), "-o", tmp.Path("bad.json")});
    EXPECT_EQ(r.exit_code, 1) << bad;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
    EXPECT_FALSE(Exists(tmp.Path("bad.json")));
  }
}

TEST(WorkflowCli, InitFromACohortAndFromAPlainFolder) {
  TempDir tmp;
  const std::string cohort = Cohort(tmp, 2, 3);
  const std::string study = tmp.Path("study");
  Ok(RunPbdvr({"workflow", "init", study, "--sessions", cohort}));
  const CsvTable m = ReadCsv(study + "/manifest.csv");
  const CsvTable original = ReadCsv(cohort + "/manifest.csv");
  ASSERT_EQ(m.num_rows(), 6u);
  for (size_t i = 0; i < m.num_rows(); ++i) {
    EXPECT_TRUE(fs::path(m.Text(i, 0)).is_absolute());
    EXPECT_TRUE(fs::equivalent(m.Text(i, 0), cohort + "/" + original.Text(i, 0)));
    for (int c = 1; c <= 4; ++c) EXPECT_EQ(m.Text(i, c), original.Text(i, c));
  }
  const std::string config = ReadText(study + "/config.yaml");
  EXPECT_NE(config.find("manifest: manifest.csv"), std::string::npos);
  EXPECT_NE(config.find("group_by: [subject, condition]"), std::string::npos);
  EXPECT_NE(ReadText(study + "/Snakefile").find("workflow/Snakefile"), std::string::npos);
  const auto again = RunPbdvr({"workflow", "init", study, "--sessions", cohort});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_EQ(CountLines(again.err), 1) << again.err;

  // A folder without a manifest: kinds from the sessions' contents, subjects from their meta.
  fs::create_directories(tmp.Path("plain"));
  Ok(RunPbdvr({"synth", "ch4-exp1", "-o", tmp.Path("plain/a.db")}));
  Ok(RunPbdvr({"synth", "ch6-session", "-o", tmp.Path("plain/b.db")}));
  Ok(RunPbdvr({"workflow", "init", tmp.Path("plain-study"), "--sessions", tmp.Path("plain")}));
  const CsvTable p = ReadCsv(tmp.Path("plain-study/manifest.csv"));
  ASSERT_EQ(p.num_rows(), 2u);
  EXPECT_EQ(p.Text(0, p.RequireColumn("kind")), "routes");
  EXPECT_EQ(p.Text(1, p.RequireColumn("kind")), "fixtures");
  EXPECT_EQ(p.Text(0, p.RequireColumn("condition")), "all");
}

// The study tables from per-session outputs made by the stage commands, against counts of
// those outputs' rows.
TEST(WorkflowCli, TablesCountWhatTheSessionsHold) {
  TempDir tmp;
  const std::string cohort = Cohort(tmp, 3, 1);
  const CsvTable m = ReadCsv(cohort + "/manifest.csv");
  const std::string results = tmp.Path("results");
  size_t demos = 0, postures = 0, attempts = 0, successes = 0;
  for (size_t i = 0; i < m.num_rows(); ++i) {
    const std::string session = cohort + "/" + m.Text(i, 0);
    const std::string dir = results + "/" + fs::path(session).stem().string();
    Ok(RunPbdvr({"workflow", "inspect", session, "-o", dir + "/info.json"}));
    const std::string& kind = m.Text(i, 4);
    if (kind == "routes") {
      Ok(RunPbdvr({"demos", session, "-o", dir + "/demos.csv"}));
      const CsvTable d = ReadCsv(dir + "/demos.csv");
      std::set<std::string> ids;
      for (size_t r = 0; r < d.num_rows(); ++r) ids.insert(d.Text(r, 0));
      demos = ids.size();
    } else if (kind == "grasps") {
      Ok(RunPbdvr({"grasp", "postures", session, "-o", dir + "/postures.csv"}));
      postures = ReadCsv(dir + "/postures.csv").num_rows();
    } else {
      Ok(RunPbdvr({"fixtures", "trials", session, "-o", dir + "/trials.csv"}));
      const CsvTable t = ReadCsv(dir + "/trials.csv");
      attempts = t.num_rows();
      for (size_t r = 0; r < t.num_rows(); ++r)
        successes += t.Text(r, t.RequireColumn("success")) == "1";
    }
  }
  Ok(RunPbdvr({"workflow", "tables", "--manifest", cohort + "/manifest.csv", "--results", results,
               "-o", tmp.Path("tables")}));
  const CsvTable s = ReadCsv(tmp.Path("tables/subjects.csv"));
  ASSERT_EQ(s.num_rows(), 3u);
  const int c_demos = s.RequireColumn("demos"), c_postures = s.RequireColumn("grasp_trials");
  const int c_attempts = s.RequireColumn("attempts"), c_rate = s.RequireColumn("success_rate");
  EXPECT_EQ(s.Integer(0, c_demos), static_cast<int64_t>(demos));        // s01: routes
  EXPECT_EQ(s.Integer(1, c_postures), static_cast<int64_t>(postures));  // s02: grasps
  EXPECT_EQ(s.Integer(2, c_attempts), static_cast<int64_t>(attempts));  // s03: fixtures
  EXPECT_NEAR(s.Number(2, c_rate), static_cast<double>(successes) / attempts, 0.0006);
  EXPECT_EQ(s.Text(0, s.RequireColumn("recognition_rate")), "");  // no predictions given
  const CsvTable c = ReadCsv(tmp.Path("tables/conditions.csv"));
  ASSERT_EQ(c.num_rows(), 2u);  // experienced (s01, s03), novice (s02)
  EXPECT_EQ(c.Text(0, 0), "experienced");
  EXPECT_EQ(c.Integer(0, c.RequireColumn("subjects")), 2);
  EXPECT_NE(ReadText(tmp.Path("tables/subjects.md")).find("| s01 |"), std::string::npos);
  EXPECT_NE(ReadText(tmp.Path("tables/conditions.tex")).find("\\begin{tabular}"),
            std::string::npos);
  // A results folder without the session outputs is an error naming the missing file.
  const auto bad = RunPbdvr({"workflow", "tables", "--manifest", cohort + "/manifest.csv",
                             "--results", tmp.Path("nothing"), "-o", tmp.Path("t2")});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("info.json"), std::string::npos) << bad.err;
  EXPECT_FALSE(Exists(tmp.Path("t2")));
}

}  // namespace
}  // namespace pbdvr::testing
