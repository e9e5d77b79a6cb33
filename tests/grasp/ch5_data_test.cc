// The synthetic grasp data set (synth ch5-grasp) and experiment 5.3.2 on it.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "pbdvr/grasp/experiment.h"
#include "pbdvr/grasp/pregrasp.h"
#include "pbdvr/grasp/session_postures.h"
#include "pbdvr/synth/ch5_grasp.h"
#include "testing/temp_dir.h"

namespace pbdvr::grasp {
namespace {

const synth::Ch5GraspData& Data() {
  static const synth::Ch5GraspData data = synth::MakeCh5GraspData({}, 1);
  return data;
}

std::vector<std::string> Experienced() { return {"e1", "e2"}; }

TEST(Ch5GraspData, DesignOfTheExperiment) {
  const auto& d = Data();
  ASSERT_EQ(d.subjects.size(), 12u);
  int male = 0, novices = 0;
  for (const auto& s : d.subjects) {
    if (!s.experienced) {
      ++novices;
      male += s.sex == "male";
    }
  }
  EXPECT_EQ(novices, 10);
  EXPECT_EQ(male, 5);
  EXPECT_EQ(d.test.postures.size(), 12u * 44u);
  EXPECT_EQ(d.training.postures.size(), 2u * 110u);
  std::map<std::pair<std::string, int>, int> count;
  for (const auto& p : d.test.postures) ++count[{p.subject, p.label}];
  for (const auto& [key, n] : count) EXPECT_EQ(n, 4) << key.first << " " << key.second;
  // Random order: not sorted by label for any subject.
  for (const auto& s : d.subjects) {
    std::vector<int> labels;
    for (const auto& p : d.test.postures) {
      if (p.subject == s.id) labels.push_back(p.label);
    }
    EXPECT_FALSE(std::is_sorted(labels.begin(), labels.end())) << s.id;
  }
}

TEST(Ch5GraspData, SameSeedSameData) {
  const auto a = synth::MakeCh5GraspData({}, 5), b = synth::MakeCh5GraspData({}, 5);
  EXPECT_EQ(PosturesToCsv(a.test.postures), PosturesToCsv(b.test.postures));
  EXPECT_NE(PosturesToCsv(a.test.postures),
            PosturesToCsv(synth::MakeCh5GraspData({}, 6).test.postures));
}

TEST(Ch5GraspData, VarianceAnalysisDropsTheThreeMcpJoints) {
  const auto m = TrainGraspModel({}, Data().training).model;
  EXPECT_EQ(m.joints.size(), 19u);
  for (int j : {7, 11, 15}) EXPECT_FALSE(std::binary_search(m.joints.begin(), m.joints.end(), j));
}

TEST(Ch5GraspData, ContactsFollowTheOppositionType) {
  // Experienced users' training postures: mean contact counts per grasp on the right side of
  // the table 5.1 thresholds, and normals inside their grasp's cones.
  std::map<int, double> sum;
  std::map<int, int> n;
  std::map<int, double> cone;
  const HeuristicConfig h = DefaultHeuristics();
  for (const auto& p : Data().training.postures) {
    sum[p.label] += p.contacts;
    ++n[p.label];
    if (h.cones.count(p.label)) cone[p.label] += ConeScore(h, p.label, p.normals);
  }
  auto mean = [&](int c) { return sum[c] / n[c]; };
  EXPECT_GT(mean(3), 10.5);
  EXPECT_LT(mean(8), 9.0);
  EXPECT_LT(mean(6), 9.5);
  EXPECT_LT(mean(2), 5.0);
  for (int c : {2, 5, 7, 10}) EXPECT_GT(cone[c] / n[c], 0.6) << "grasp " << c;
}

TEST(Ch5GraspData, Experiment532ShapeLikeTheThesis) {
  const auto a = RunRecognitionExperiment({}, Data().training, Data().test, Experienced());
  RecognitionExperimentOptions off;
  off.use_heuristics = false;
  const auto b = RunRecognitionExperiment(off, Data().training, Data().test, Experienced());
  std::printf("with heuristics: %s\nwithout: %s\n", a.summary.c_str(), b.summary.c_str());
  for (const auto& r : a.inexperienced_rates)
    std::printf("  %s %d/%d\n", r.name.c_str(), r.correct, r.trials);
  for (int r = 0; r < kNumGrasps; ++r) {
    std::printf("  %2d:", r + 1);
    for (int c = 0; c < kNumGrasps; ++c) std::printf(" %2d", a.inexperienced_confusion[r][c]);
    std::printf("\n");
  }
  EXPECT_GT(a.experienced_rate, a.inexperienced_rate);
  EXPECT_GT(a.experienced_rate, 0.88);
  EXPECT_GT(a.inexperienced_rate, 0.70);
  EXPECT_LT(a.inexperienced_rate, 0.92);
  // Thesis: about 20 points; this model gives about 9 (see the report).
  EXPECT_GT(a.inexperienced_rate - b.inexperienced_rate, 0.05);
}

TEST(Ch5GraspData, DemoSessionGivesPosturesAndPregrasp) {
  const pbdvr::testing::TempDir dir;
  const std::string path = dir.Path("ch5_demo.db");
  std::filesystem::remove(path);
  synth::WriteCh5GraspDemoSession(path, 3);
  const auto postures = PosturesFromSession({}, path);
  ASSERT_EQ(postures.size(), 2u);
  EXPECT_EQ(postures[0].label, 10);
  EXPECT_EQ(postures[1].label, 7);
  EXPECT_EQ(postures[0].subject, "e1");
  EXPECT_GT(postures[0].contacts, 0);
  EXPECT_EQ(postures[0].normals.size(), static_cast<size_t>(postures[0].contacts));
  // The normals came back into the hand frame: the tripod's fit its cones.
  EXPECT_GT(ConeScore(DefaultHeuristics(), 7, postures[1].normals), 0.5);
  PregraspOptions o;
  o.grasp = 2;
  const PregraspPlan plan = PlanPregrasp(o, path);
  EXPECT_EQ(plan.status, PregraspPlan::Status::kOk);
  EXPECT_LE(plan.fit.max_error_m, o.fit.tolerance_m + 1e-9);
  EXPECT_EQ(plan.orientations.size(), plan.trajectory.waypoints.size());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(plan.preshape_rad[k], 0.9 * plan.grasp_rad[k], 1e-12);
  EXPECT_EQ(plan.preshape_rad[3], plan.grasp_rad[3]);
  // The path ends where the hand was at the grasp.
  EXPECT_LT((plan.trajectory.waypoints.back().position_m - plan.fit.curve.Evaluate(1.0)).norm(),
            1e-9);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace pbdvr::grasp
