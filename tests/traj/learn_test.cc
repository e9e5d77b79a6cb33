#include "pbdvr/traj/learn.h"

#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/synth/ch4_learning.h"

namespace pbdvr::traj {
namespace {

std::set<std::set<int>> LearnPartition(const std::vector<int>& labels) {
  std::set<std::set<int>> out;
  for (const auto& m : ClusterMembers(labels)) out.insert({m.begin(), m.end()});
  return out;
}

TEST(Learn, Experiment4GivesTheThreeRoutesAsClustersOf5_3_4) {
  const auto demos = synth::Ch4Exp4Demos(1);
  LearnOptions o;
  o.ApplySeed();
  const LearnResult r = RunLearn(o, demos);
  // The generator's routes are the truth: clusters {1,6,8,10,12}, {2,5,11}, {3,4,7,9}.
  std::vector<int> truth;
  for (int route : synth::Ch4Exp4Routes()) truth.push_back(route + 1);
  EXPECT_EQ(LearnPartition(r.clusters.clustering.labels), LearnPartition(truth));
  EXPECT_EQ(r.clusters.clustering.labels, truth);  // numbered by first member, as table 4.1
  EXPECT_EQ(r.clusters.equalized_length, 159);
  ASSERT_EQ(r.selection.clusters.size(), 3u);
  for (const auto& c : r.selection.clusters) {
    EXPECT_TRUE(c.trained);
    EXPECT_EQ(std::count(c.selected.begin(), c.selected.end(), true), 2);
    EXPECT_LE(c.iterations, 20) << "cluster " << c.cluster;
  }
  ASSERT_EQ(r.trajectories.size(), 3u);
  for (const auto& t : r.trajectories) {
    EXPECT_TRUE(t.fitted);
    EXPECT_GT(t.trajectory.length_m, 0.5);
    EXPECT_FALSE(t.trajectory.waypoints.empty());
    // Each curve starts near the common start and ends near the goal.
    EXPECT_LT((t.trajectory.waypoints.front().position_m - synth::Ch4Scene().start_m).norm(), 0.02);
    EXPECT_LT((t.trajectory.waypoints.back().position_m - synth::Ch4Scene().goal_m).norm(), 0.02);
  }
  // Same seed, same result.
  const LearnResult again = RunLearn(o, demos);
  for (size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(again.selection.clusters[c].loglik, r.selection.clusters[c].loglik);
  }
  // The CSV writers name demos by their ids.
  std::ostringstream csv;
  WriteClustersCsv(csv, r.clusters);
  EXPECT_EQ(csv.str().substr(0, 28), "demo,cluster\n1,1\n2,2\n3,3\n4,3");
}

TEST(Learn, DtwAndArcLengthVariantsAgreeOnExperiment4) {
  const auto demos = synth::Ch4Exp4Demos(2);
  ClusterStageOptions o;
  o.distance.metric = DistanceMetric::kDtw;
  const auto dtw = RunClusterStage(o, demos);
  o.distance.metric = DistanceMetric::kMean;
  o.equalize.method = signal::EqualizeMethod::kArcLength;
  const auto arc = RunClusterStage(o, demos);
  EXPECT_EQ(LearnPartition(dtw.clustering.labels), LearnPartition(arc.clustering.labels));
  EXPECT_EQ(dtw.clustering.num_clusters, 3);
}

TEST(Learn, OneDemonstrationIsOneUntrainedClusterWithATrajectory) {
  auto demos = synth::Ch4Exp4Demos(3);
  demos.resize(1);
  const LearnResult r = RunLearn({}, demos);
  EXPECT_EQ(r.clusters.clustering.num_clusters, 1);
  ASSERT_EQ(r.selection.clusters.size(), 1u);
  EXPECT_FALSE(r.selection.clusters[0].trained);
  ASSERT_EQ(r.trajectories.size(), 1u);
  EXPECT_TRUE(r.trajectories[0].fitted);
}

TEST(Learn, IdenticalDemonstrationsGiveOneClusterAndFiniteScores) {
  auto demos = synth::Ch4Exp4Demos(4);
  for (int i = 1; i < 4; ++i) {
    demos[i].position_m = demos[0].position_m;
    demos[i].t_s = demos[0].t_s;
  }
  demos.resize(4);
  const LearnResult r = RunLearn({}, demos);
  EXPECT_EQ(r.clusters.clustering.num_clusters, 1);
  for (double l : r.selection.clusters[0].loglik) EXPECT_TRUE(std::isfinite(l));
}

TEST(Learn, BadDemonstrationsAreErrors) {
  auto demos = synth::Ch4Exp4Demos(5);
  EXPECT_THROW(RunLearn({}, {}), Error);
  auto one_sample = demos;
  one_sample[3].position_m.resize(1);
  one_sample[3].t_s.resize(1);
  EXPECT_THROW(RunLearn({}, one_sample), Error);
  auto nan = demos;
  nan[2].position_m[10].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RunLearn({}, nan), Error);
  auto short_demos = demos;  // 60 samples: 5 STFT frames, fewer than 10 states
  for (auto& d : short_demos) {
    d.position_m.resize(60);
    d.t_s.resize(60);
  }
  EXPECT_THROW(RunLearn({}, short_demos), Error);
  LearnOptions too_many;
  too_many.clustering.cluster.num_clusters = 13;
  EXPECT_THROW(RunLearn(too_many, demos), Error);
}

}  // namespace
}  // namespace pbdvr::traj
