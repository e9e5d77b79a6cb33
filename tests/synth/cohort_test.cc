// `synth cohort`: the plan (kinds, conditions, seeds independent of N and K), the manifest,
// same seed same bytes, and each kind of session read back by the readers the workflow uses,
// checked against the models that drew it (routes' end points, the chapter-5 labels, the
// chapter-6 simulated outcomes).

#include "pbdvr/synth/cohort.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/grasp/session_postures.h"
#include "pbdvr/guidance/session_trials.h"
#include "pbdvr/guidance/simulation.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/inspect.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/ch5_grasp.h"
#include "pbdvr/synth/registry.h"
#include "testing/temp_dir.h"

namespace pbdvr::synth {
namespace {

namespace fs = std::filesystem;
using pbdvr::testing::ReadText;
using pbdvr::testing::TempDir;

CohortOptions Small(int subjects, int sessions, uint64_t seed = 7) {
  CohortOptions o;
  o.subjects = subjects;
  o.sessions_per_subject = sessions;
  o.demos_per_route = 1;
  o.samples_per_demo = 40;
  o.grasps_per_session = 1;
  o.random_seed = seed;
  return o;
}

TEST(CohortPlan, KindsTakeTurnsAndConditionsAlternate) {
  const auto plan = PlanCohort(Small(4, 3));
  ASSERT_EQ(plan.size(), 12u);
  std::map<std::string, std::set<std::string>> kinds;
  for (const auto& s : plan) {
    kinds[s.subject].insert(s.kind);
    const int index = std::stoi(s.subject.substr(1));
    EXPECT_EQ(s.condition, index % 2 ? "experienced" : "novice") << s.subject;
    EXPECT_EQ(s.path,
              "sessions/" + s.subject + "_" + std::to_string(s.session) + "_" + s.kind + ".db");
  }
  for (const auto& [subject, k] : kinds) EXPECT_EQ(k.size(), 3u) << subject;
  // With one session each, consecutive subjects still get different kinds.
  const auto one = PlanCohort(Small(3, 1));
  EXPECT_EQ(std::set<std::string>({one[0].kind, one[1].kind, one[2].kind}).size(), 3u);
}

TEST(CohortPlan, SessionSeedsDoNotDependOnTheCohortSize) {
  const auto big = PlanCohort(Small(12, 5)), small = PlanCohort(Small(3, 2));
  std::map<std::string, uint64_t> seeds;
  for (const auto& s : big) seeds[s.path] = s.seed;
  for (const auto& s : small) EXPECT_EQ(seeds.at(s.path), s.seed) << s.path;
  std::set<uint64_t> distinct;
  for (const auto& s : big) distinct.insert(s.seed);
  EXPECT_EQ(distinct.size(), big.size());
  EXPECT_EQ(PlanCohort(Small(120, 1)).front().subject, "s001");  // zero-padded to sort
}

TEST(CohortPlan, Check) {
  EXPECT_EQ(Small(1, 1).Check(), "");
  EXPECT_NE(Small(0, 1).Check(), "");
  EXPECT_NE(Small(1, 0).Check(), "");
  CohortOptions o = Small(1, 1);
  o.samples_per_demo = 2;
  EXPECT_NE(o.Check(), "");
}

TEST(Cohort, SameSeedSameBytesAndManifestMatchesTheSessions) {
  TempDir a, b, c;
  WriteCohort(Small(3, 2), a.Path("study"), false);
  WriteCohort(Small(3, 2), b.Path("study"), false);
  WriteCohort(Small(3, 2, 8), c.Path("study"), false);
  const CsvTable m = ReadCsv(a.Path("study/manifest.csv"));
  ASSERT_EQ(m.header,
            (std::vector<std::string>{"path", "subject", "condition", "session", "kind", "seed"}));
  ASSERT_EQ(m.num_rows(), 6u);
  int differ = 0;
  for (size_t i = 0; i < m.num_rows(); ++i) {
    const std::string rel = "study/" + m.Text(i, 0);
    EXPECT_EQ(ReadText(a.Path(rel)), ReadText(b.Path(rel))) << rel;
    differ += ReadText(a.Path(rel)) != ReadText(c.Path(rel));
    const auto meta = session::SessionReader(a.Path(rel)).Meta();
    EXPECT_EQ(meta.at("subject"), m.Text(i, 1));
    EXPECT_EQ(meta.at("condition"), m.Text(i, 2));
    EXPECT_EQ(meta.at("session"), m.Text(i, 3));
    EXPECT_EQ(meta.at("kind"), m.Text(i, 4));
    EXPECT_EQ(meta.at("created_utc"), "1970-01-01T00:00:00Z");
    EXPECT_TRUE(session::ValidateSession(a.Path(rel), {}).empty()) << rel;
  }
  EXPECT_EQ(differ, 6);
  EXPECT_EQ(ReadText(a.Path("study/manifest.csv")), ReadText(b.Path("study/manifest.csv")));
  // An existing folder is kept unless overwrite.
  EXPECT_THROW(WriteCohort(Small(3, 2), a.Path("study"), false), Error);
}

const CohortSession& First(const std::vector<CohortSession>& plan, const std::string& kind) {
  for (const auto& s : plan) {
    if (s.kind == kind) return s;
  }
  throw std::runtime_error("no " + kind);
}

TEST(Cohort, RoutesAreThePickAndPlaceOfChapter4) {
  TempDir t;
  CohortOptions o = Small(1, 3);
  o.demos_per_route = 2;
  WriteCohort(o, t.Path("s"), false);
  const auto plan = PlanCohort(o);
  const auto& s = First(plan, "routes");
  const auto demos = session::ExtractDemonstrations(session::SessionReader(t.Path("s/" + s.path)));
  ASSERT_EQ(demos.size(), 6u);
  std::map<std::string, int> routes;
  for (const auto& d : demos) {
    EXPECT_EQ(d.position_m.size(), 40u);
    // Start and goal of experiments 4-5, up to tremor and tracker noise.
    EXPECT_LT((d.position_m.front() - Eigen::Vector3d(0.0, 0.1, 0.03)).norm(), 0.01);
    EXPECT_LT((d.position_m.back() - Eigen::Vector3d(0.6, 0.1, 0.03)).norm(), 0.01);
    // Route A passes beside the box (y < 0), C beside the cylinder (y > 0.3) at x = 0.3.
    double y_mid = 0, best = 1e9;
    for (const auto& p : d.position_m) {
      if (std::abs(p.x() - 0.3) < best) best = std::abs(p.x() - 0.3), y_mid = p.y();
    }
    ++routes[y_mid < 0 ? "A" : (y_mid > 0.3 ? "C" : "B")];
  }
  EXPECT_EQ(routes, (std::map<std::string, int>{{"A", 2}, {"B", 2}, {"C", 2}}));
}

TEST(Cohort, GraspsCarryTheChapter5LabelsInOrder) {
  TempDir t;
  CohortOptions o = Small(2, 3);
  o.grasps_per_session = 2;
  WriteCohort(o, t.Path("s"), false);
  for (const auto& s : PlanCohort(o)) {
    if (s.kind != "grasps") continue;
    const auto postures = grasp::PosturesFromSession({}, t.Path("s/" + s.path));
    // The same draw as the generator: the first number of the session's stream seeds ch5.
    Rng rng(s.seed);
    Ch5GraspModel model;
    model.trials_per_grasp = 2;
    model.training_repetitions = 1;
    const auto data = MakeCh5GraspData(model, rng.NextU64());
    std::vector<int> expected;
    const std::string style = s.condition == "novice" ? "s01" : "e1";
    for (const auto& p : data.test.postures) {
      if (p.subject == style) expected.push_back(p.label);
    }
    std::vector<int> labels;
    for (const auto& p : postures) {
      labels.push_back(p.label);
      EXPECT_EQ(p.subject, s.subject);
      EXPECT_GT(p.contacts, 0);
    }
    EXPECT_EQ(labels, expected) << s.path;
    EXPECT_EQ(labels.size(), 22u);
  }
}

void CheckTrials(const std::vector<guidance::Trial>& got,
                 const std::vector<guidance::Trial>& expected, const CohortSession& s) {
  ASSERT_EQ(got.size(), expected.size()) << s.path;
  ASSERT_GT(expected.size(), 15u);  // 2 levels x at least 2 fixtures x at least 4 attempts
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(got[i].subject, s.subject);
    EXPECT_EQ(got[i].experiment, s.experiment);
    EXPECT_EQ(got[i].fixture, expected[i].fixture) << i;
    EXPECT_EQ(got[i].success, expected[i].success) << s.path << " " << i;
    EXPECT_NEAR(got[i].id, expected[i].id, 0.006) << i;
    EXPECT_NEAR(got[i].time_s, expected[i].time_s, 1e-6) << i;
  }
}

TEST(Cohort, FixtureTrialsAreTheSimulatedOutcomes) {
  TempDir t;
  const CohortOptions o = Small(1, 9);
  WriteCohort(o, t.Path("s"), false);
  std::vector<int> experiments;
  for (const auto& s : PlanCohort(o)) {
    if (s.kind != "fixtures") continue;
    experiments.push_back(s.experiment);
    const auto result = guidance::TrialsFromSession({}, t.Path("s/" + s.path));
    Rng rng(s.seed);
    guidance::SimulationOptions sim;
    sim.experiment = s.experiment;
    sim.subjects = s.experiment == 3 ? 2 : 1;  // experiment 3 splits its subjects in two
    sim.random_seed = rng.NextU64();
    std::vector<guidance::Trial> expected;
    std::set<double> levels;
    const auto trials = guidance::SimulateExperiment(sim).trials;
    for (const auto& trial : trials) {
      if (trial.subject != trials.front().subject) continue;
      if (!levels.count(trial.id) && levels.size() == 2) break;
      levels.insert(trial.id);
      expected.push_back(trial);
    }
    CheckTrials(result.trials, expected, s);
  }
  // Different experiments, so that the subject's sessions hold different tasks.
  EXPECT_EQ(experiments, (std::vector<int>{1, 2, 3}));
}

TEST(Cohort, RegisteredWithItsSizes) {
  TempDir t;
  GeneratorRequest r;
  r.random_seed = 3;
  r.out = t.Path("c");
  r.subjects = 2;
  r.sessions_per_subject = 1;
  const Generator& g = FindGenerator("cohort");
  EXPECT_TRUE(g.sized);
  EXPECT_NE(g.run(r).find("2 subjects x 1 sessions"), std::string::npos);
  EXPECT_EQ(ReadCsv(t.Path("c/manifest.csv")).num_rows(), 2u);
  EXPECT_FALSE(FindGenerator("ch4-exp1").sized);
}

}  // namespace
}  // namespace pbdvr::synth
