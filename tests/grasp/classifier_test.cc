#include "pbdvr/grasp/classifier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pbdvr/core/error.h"
#include "test_util.h"

namespace pbdvr::grasp {
namespace {

using testing::MakePosture;
using testing::RandomSet;

// Brute force: the label of the nearest training posture over all 22 joints (lower label on
// ties), written independently of the classifier.
int BruteForceNearest(const std::vector<Posture>& train, const Posture& q) {
  double best = std::numeric_limits<double>::infinity();
  int label = 0;
  for (const auto& t : train) {
    double d = 0;
    for (int j = 0; j < kNumJoints; ++j) d += std::pow(t.angles_rad[j] - q.angles_rad[j], 2);
    if (d < best || (d == best && t.label < label)) {
      best = d;
      label = t.label;
    }
  }
  return label;
}

TEST(GraspClassifier, NoHeuristicsAllFeaturesEqualsBruteForceOneNN) {
  const PostureSet train = RandomSet(7, 5, 0.25, "a");
  const PostureSet test = RandomSet(8, 6, 0.25, "b");
  GraspTrainOptions o;
  o.features = "all";
  o.patterns = PatternKind::kAll;
  const GraspModel model = TrainGraspModel(o, train).model;
  ASSERT_EQ(model.joints.size(), 22u);
  GraspClassifyOptions c;
  c.use_heuristics = false;
  const auto result = ClassifyPostures(c, model, test);
  ASSERT_EQ(result.predictions.size(), test.postures.size());
  int disagreements = 0, errors = 0;
  for (size_t i = 0; i < test.postures.size(); ++i) {
    disagreements +=
        result.predictions[i].predicted != BruteForceNearest(train.postures, test.postures[i]);
    errors += result.predictions[i].predicted != test.postures[i].label;
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(errors, 0);  // the data are hard enough that 1-NN makes mistakes
}

TEST(GraspClassifier, MeanPatternsEqualNearestClassMean) {
  const PostureSet train = RandomSet(9, 4, 0.2, "a");
  const PostureSet test = RandomSet(10, 3, 0.3, "b");
  GraspTrainOptions o;
  o.features = "all";
  const GraspModel model = TrainGraspModel(o, train).model;
  ASSERT_EQ(model.patterns.size(), 11u);
  std::vector<Posture> means;
  for (int c = 1; c <= kNumGrasps; ++c) {
    Posture m = MakePosture("m", c, c, 0.0);
    int n = 0;
    for (const auto& p : train.postures) {
      if (p.label != c) continue;
      ++n;
      for (int j = 0; j < kNumJoints; ++j) m.angles_rad[j] += p.angles_rad[j];
    }
    for (auto& a : m.angles_rad) a /= n;
    means.push_back(m);
  }
  for (const auto& q : test.postures) {
    EXPECT_EQ(ClassifyPosture(model, q, nullptr).predicted, BruteForceNearest(means, q));
  }
}

TEST(GraspClassifier, RankingIsSortedByDistance) {
  const PostureSet train = RandomSet(11, 3, 0.1, "a");
  const GraspModel model = TrainGraspModel({.features = "all"}, train).model;
  const auto c = ClassifyPosture(model, MakePosture("q", 1, 4, 0.43), nullptr);
  ASSERT_EQ(c.ranking.size(), 11u);
  for (size_t i = 1; i < c.distances.size(); ++i) EXPECT_LE(c.distances[i - 1], c.distances[i]);
  EXPECT_EQ(c.nearest, 4);
}

TEST(GraspClassifier, VarianceAnalysisDropsLowVarianceJoints) {
  // Joints 7, 11, 15 (middle, ring, pinky MCP) barely move: SD 0.05 < 0.1 rad; the others have
  // an exactly known spread across grasps.
  PostureSet train;
  train.source = "t";
  Rng rng(3);
  for (const char* s : {"e1", "e2"}) {
    int trial = 0;
    for (int c = 1; c <= kNumGrasps; ++c) {
      for (int k = 0; k < 10; ++k) {
        Posture p = MakePosture(s, ++trial, c, 0.0);
        for (int j = 0; j < kNumJoints; ++j) {
          const bool quiet = j == 7 || j == 11 || j == 15;
          p.angles_rad[j] = quiet ? 0.4 + rng.Normal(0, 0.05) : 0.15 * c + rng.Normal(0, 0.05);
        }
        train.postures.push_back(p);
      }
    }
  }
  const auto r = TrainGraspModel({}, train);
  EXPECT_EQ(r.model.joints.size(), 19u);
  for (int j : {7, 11, 15}) {
    EXPECT_FALSE(std::binary_search(r.model.joints.begin(), r.model.joints.end(), j));
    EXPECT_LT(r.model.joint_variance_rad2[j], 0.01);
  }
  // Spread of 0.15 * c over c = 1..11 (each repeated 10 times): variance 0.15^2 * 11 * 10 * 12
  // / (12 * 109) ... computed directly here.
  double mean = 0, var = 0;
  for (int c = 1; c <= 11; ++c) mean += 0.15 * c / 11;
  for (int c = 1; c <= 11; ++c) var += 10 * std::pow(0.15 * c - mean, 2);
  var /= 109;
  EXPECT_NEAR(r.model.joint_variance_rad2[0], var + 0.05 * 0.05, 0.006);
}

TEST(GraspClassifier, FeatureListSelectsNamedJoints) {
  const PostureSet train = RandomSet(1, 2, 0.1, "a");
  const auto m = TrainGraspModel({.features = "wrist_yaw, thumb_ip"}, train).model;
  EXPECT_EQ(m.joints, (std::vector<int>{2, 21}));
  EXPECT_THROW(TrainGraspModel({.features = "thumb_ip,elbow"}, train), Error);
}

TEST(GraspClassifier, ClassWithoutTrainingPostureIsNotTrained) {
  PostureSet train = RandomSet(1, 2, 0.1, "a");
  std::erase_if(train.postures, [](const Posture& p) { return p.label == 9; });
  const GraspModel m = TrainGraspModel({}, train).model;
  EXPECT_EQ(m.classes, (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 10, 11}));
  for (const auto& p : m.patterns) EXPECT_NE(p.label, 9);
  // Its test postures are classified as some trained class.
  const auto r = ClassifyPostures({.use_heuristics = false}, m, RandomSet(2, 2, 0.1, "b"));
  for (const auto& p : r.predictions) EXPECT_NE(p.predicted, 9);
  EXPECT_THROW(TrainGraspModel({.subject = "nobody"}, RandomSet(1, 2, 0.1, "a")), Error);
}

TEST(GraspClassifier, ModelJsonRoundTrip) {
  const auto m = TrainGraspModel({}, RandomSet(5, 3, 0.2, "a")).model;
  const auto back = GraspModelFromJson(GraspModelToJson(m), "m.json");
  EXPECT_EQ(back.joints, m.joints);
  ASSERT_EQ(back.patterns.size(), m.patterns.size());
  for (size_t i = 0; i < m.patterns.size(); ++i) {
    EXPECT_EQ(back.patterns[i].label, m.patterns[i].label);
    EXPECT_EQ(back.patterns[i].features_rad, m.patterns[i].features_rad);
  }
  Json j = GraspModelToJson(m);
  j["patterns"].erase(3);
  EXPECT_THROW(GraspModelFromJson(j, "m.json"), Error);  // a class without a pattern
  j = GraspModelToJson(m);
  j["patterns"][0]["angles_rad"].erase(0);
  EXPECT_THROW(GraspModelFromJson(j, "m.json"), Error);
}

}  // namespace
}  // namespace pbdvr::grasp
