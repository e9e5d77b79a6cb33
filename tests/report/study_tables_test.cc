// The workflow's study tables against sums worked by hand over a tiny study written here:
// two subjects in condition A (routes and fixtures sessions), one in B (grasps), and a
// two-folder parameter sweep.

#include "pbdvr/report/study_tables.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "pbdvr/core/error.h"
#include "pbdvr/grasp/evaluation.h"
#include "pbdvr/grasp/postures.h"
#include "pbdvr/guidance/trials.h"
#include "pbdvr/session/demos.h"
#include "testing/temp_dir.h"

namespace pbdvr::report {
namespace {

using pbdvr::testing::TempDir;
using pbdvr::testing::WriteText;
namespace fs = std::filesystem;

session::Demonstration Demo(int id, std::vector<double> t, std::vector<Eigen::Vector3d> p) {
  session::Demonstration d;
  d.index = id;
  d.t_s = std::move(t);
  d.position_m = std::move(p);
  return d;
}

class StudyTables : public ::testing::Test {
 protected:
  void SetUp() override {
    results_ = tmp_.Path("results");
    Session("s01_1_routes", 10.0);
    Session("s01_2_fixtures", 20.0);
    Session("s02_1_grasps", 5.0);
    Session("s03_1_routes", 4.0);
    // s01: two demonstrations, 2.5 s and 0.5 + 0.12 + 0.1 = 0.72 m in all.
    session::WriteDemonstrationsCsv(
        Out("s01_1_routes/demos.csv"),
        {Demo(0, {0, 1, 2}, {{0, 0, 0}, {0.3, 0.4, 0}, {0.3, 0.4, 0.12}}),
         Demo(1, {0, 0.5}, {{0, 0, 0}, {0, 0, 0.1}})});
    // s03: one of 1 s and 0.2 m.
    session::WriteDemonstrationsCsv(Out("s03_1_routes/demos.csv"),
                                    {Demo(0, {0, 1}, {{0.1, 0, 0}, {0.1, 0.2, 0}})});
    // s01: an error then a success in 2 s; then a success in 4 s with another aid.
    std::vector<guidance::Trial> trials = {{1, "s01", 5.81, "none", 1, false, false, 1.5},
                                           {1, "s01", 5.81, "none", 2, true, false, 2.0},
                                           {1, "s01", 5.81, "color", 1, true, false, 4.0}};
    std::ostringstream csv;
    guidance::WriteTrialsCsv(csv, trials);
    WriteText(Out("s01_2_fixtures/trials.csv"), csv.str());
    // s02: two grasp trials, one recognised.
    std::vector<grasp::Posture> postures(2);
    for (int i = 0; i < 2; ++i) {
      postures[i].subject = "s02";
      postures[i].trial = i + 1;
      postures[i].label = i + 1;
    }
    WriteText(Out("s02_1_grasps/postures.csv"), grasp::PosturesToCsv(postures));
    WriteText(tmp_.Path("pred.csv"), grasp::PredictionsToCsv({{"s02", 1, 1, 1}, {"s02", 2, 2, 5}}));
    WriteText(tmp_.Path("manifest.csv"),
              "path,subject,condition,kind\n"
              "sessions/s01_1_routes.db,s01,A,routes\n"
              "sessions/s01_2_fixtures.db,s01,A,fixtures\n"
              "sessions/s02_1_grasps.db,s02,B,grasps\n"
              "sessions/s03_1_routes.db,s03,A,routes\n");
  }
  std::string Out(const std::string& relative) {
    const fs::path p = fs::path(results_) / relative;
    fs::create_directories(p.parent_path());
    return p.string();
  }
  void Session(const std::string& stem, double duration_s) {
    WriteText(Out(stem + "/info.json"), "{\"duration_s\": " + std::to_string(duration_s) + "}");
  }
  StudyTablesInput Input() const {
    return {tmp_.Path("manifest.csv"), results_, {tmp_.Path("pred.csv")}};
  }
  TempDir tmp_;
  std::string results_;
};

TEST_F(StudyTables, SubjectsAndConditionsAreTheHandSums) {
  const StudyTablesResult r = MakeStudyTables(Input());
  EXPECT_EQ(r.summary, "3 subjects, 2 conditions");
  ASSERT_EQ(r.by_subject.rows.size(), 3u);
  // subject, condition, sessions, duration, demos, mean demo time, mean path, grasp trials,
  // recognition rate, attempts, success rate, mean success time.
  using Row = std::vector<std::string>;
  EXPECT_EQ(r.by_subject.rows[0],
            (Row{"s01", "A", "2", "30.0", "2", "1.25", "0.360", "0", "", "3", "0.667", "3.00"}));
  EXPECT_EQ(r.by_subject.rows[1],
            (Row{"s02", "B", "1", "5.0", "0", "", "", "2", "0.500", "0", "", ""}));
  EXPECT_EQ(r.by_subject.rows[2],
            (Row{"s03", "A", "1", "4.0", "1", "1.00", "0.200", "0", "", "0", "", ""}));
  // Condition A pools s01 and s03: 3 demos of 3.5 s and 0.92 m in all.
  ASSERT_EQ(r.by_condition.rows.size(), 2u);
  EXPECT_EQ(r.by_condition.rows[0],
            (Row{"A", "2", "3", "34.0", "3", "1.17", "0.307", "0", "", "3", "0.667", "3.00"}));
  EXPECT_EQ(r.by_condition.rows[1],
            (Row{"B", "1", "1", "5.0", "0", "", "", "2", "0.500", "0", "", ""}));
  EXPECT_EQ(r.by_subject.columns.size(), r.by_subject.rows[0].size());
}

TEST_F(StudyTables, RefusesASubjectInTwoConditions) {
  WriteText(tmp_.Path("manifest.csv"),
            "path,subject,condition,kind\n"
            "sessions/s01_1_routes.db,s01,A,routes\n"
            "sessions/s03_1_routes.db,s01,B,routes\n");
  try {
    MakeStudyTables({tmp_.Path("manifest.csv"), results_, {}});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("subject s01 is also in condition A"), std::string::npos)
        << e.what();
  }
}

TEST_F(StudyTables, RefusesAPredictionForAnotherSubjectAndAMissingOutput) {
  WriteText(tmp_.Path("pred.csv"), grasp::PredictionsToCsv({{"s09", 1, 1, 1}}));
  EXPECT_THROW(MakeStudyTables(Input()), Error);
  fs::remove(Out("s03_1_routes/demos.csv"));
  EXPECT_THROW(MakeStudyTables({tmp_.Path("manifest.csv"), results_, {}}), Error);
}

TEST(SweepComparison, OneRowPerFolderWithTheSweptValues) {
  TempDir tmp;
  const std::string summary =
      R"({"num_demos": 5, "num_clusters": 2, "clusters": [
           {"converged": true, "trajectory": "t0.json", "control_points": 8, "length_m": 0.5,
            "fit_max_error_m": 0.002},
           {"converged": true, "trajectory": "t1.json", "control_points": 11, "length_m": 0.7,
            "fit_max_error_m": 0.0031},
           {"converged": false}]})";
  std::vector<std::string> dirs;
  for (const char* combo : {"a=1,b=x", "a=3,b=y"}) {
    const fs::path d = fs::path(tmp.dir()) / combo / "learn";
    fs::create_directories(d);
    WriteText((d / "summary.json").string(), summary);
    dirs.push_back(d.string());
  }
  const SweepComparisonResult r = MakeSweepComparison(dirs);
  EXPECT_EQ(r.keys, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(r.table.columns.size(), 9u);
  ASSERT_EQ(r.table.rows.size(), 2u);
  EXPECT_EQ(r.table.rows[0],
            (std::vector<std::string>{"1", "x", "5", "2", "2", "2", "9.5", "0.600", "0.0031"}));
  EXPECT_EQ(r.table.rows[1][0], "3");
  EXPECT_EQ(r.summary, "2 combinations of a, b");
  // Folders that sweep different keys, or are not named KEY=VALUE, are refused.
  const fs::path other = fs::path(tmp.dir()) / "c=1" / "learn";
  fs::create_directories(other);
  WriteText((other / "summary.json").string(), summary);
  EXPECT_THROW(MakeSweepComparison({dirs[0], other.string()}), Error);
  EXPECT_THROW(ParseSweepCombination("a=1,oops"), Error);
  EXPECT_THROW(ParseSweepCombination("=1"), Error);
  EXPECT_EQ(ParseSweepCombination("hmm.states=5,cluster.threshold=0.03").size(), 2u);
}

}  // namespace
}  // namespace pbdvr::report
