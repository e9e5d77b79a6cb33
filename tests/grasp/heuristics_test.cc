#include "pbdvr/grasp/heuristics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "pbdvr/core/error.h"
#include "pbdvr/grasp/classifier.h"
#include "test_util.h"

namespace pbdvr::grasp {
namespace {

using testing::MakePosture;
constexpr double kDeg = std::numbers::pi / 180.0;

// A model whose grasp c sits at value v[c] on every joint (default 10 c, far from the rest).
GraspModel ModelWith(const std::map<int, double>& v) {
  GraspModel m;
  for (int j = 0; j < kNumJoints; ++j) m.joints.push_back(j);
  for (int c = 1; c <= kNumGrasps; ++c) {
    const double value = v.count(c) ? v.at(c) : 10.0 * c;
    m.patterns.push_back({c, std::vector<double>(kNumJoints, value)});
  }
  return m;
}

int Decide(const GraspModel& m, double value, int contacts, std::vector<ContactNormal> normals = {},
           const HeuristicConfig& h = DefaultHeuristics()) {
  Posture p = MakePosture("s", 1, 1, value);
  p.contacts = contacts;
  p.normals = std::move(normals);
  return ClassifyPosture(m, p, &h).predicted;
}

ContactNormal PlaneNormal(const std::string& part, double deg) {
  return {part, Eigen::Vector3d(std::cos(deg * kDeg), std::sin(deg * kDeg), 0.0)};
}

TEST(GraspHeuristics, DefaultsAreValidAndEqualTheConfigFile) {
  const HeuristicConfig d = DefaultHeuristics();
  EXPECT_EQ(d.Check(), "");
  const HeuristicConfig f =
      ReadHeuristicsFile(std::string(PBDVR_SOURCE_DIR) + "/datasets/grasp/heuristics.json");
  const Json a = HeuristicsToJson(d), b = HeuristicsToJson(f);
  EXPECT_EQ(a["rules"], b["rules"]);
  EXPECT_EQ(a["rank_window"], b["rank_window"]);
  ASSERT_EQ(d.cones.size(), f.cones.size());
  for (const auto& [label, cones] : d.cones) {
    ASSERT_EQ(cones.size(), f.cones.at(label).size()) << label;
    for (size_t i = 0; i < cones.size(); ++i) {
      EXPECT_LT((cones[i].axis_hand - f.cones.at(label)[i].axis_hand).norm(), 1e-12);
      EXPECT_NEAR(cones[i].half_angle_rad, f.cones.at(label)[i].half_angle_rad, 1e-12);
      EXPECT_EQ(cones[i].line, f.cones.at(label)[i].line);
    }
  }
}

TEST(GraspHeuristics, Rule3v8FlipsAtTenContacts) {
  const GraspModel m = ModelWith({{3, 3.0}, {8, 3.2}});
  // Nearest is 3, runner-up 8.
  EXPECT_EQ(Decide(m, 3.05, 11), 3);
  EXPECT_EQ(Decide(m, 3.05, 10), 8);
  // Nearest is 8.
  EXPECT_EQ(Decide(m, 3.15, 11), 3);
  EXPECT_EQ(Decide(m, 3.15, 10), 8);
  // Unknown contacts: the nearest-neighbour decision stands.
  EXPECT_EQ(Decide(m, 3.05, -1), 3);
  EXPECT_EQ(Decide(m, 3.15, -1), 8);
}

TEST(GraspHeuristics, Rule3v6FlipsAtTenContacts) {
  const GraspModel m = ModelWith({{3, 3.0}, {6, 3.2}});
  EXPECT_EQ(Decide(m, 3.15, 11), 3);
  EXPECT_EQ(Decide(m, 3.15, 10), 6);
  EXPECT_EQ(Decide(m, 3.05, 10), 6);
}

TEST(GraspHeuristics, Rule3v2FlipsAtFiveContacts) {
  const GraspModel m = ModelWith({{3, 3.0}, {2, 3.2}});
  EXPECT_EQ(Decide(m, 3.15, 6), 3);
  EXPECT_EQ(Decide(m, 3.15, 5), 2);
  EXPECT_EQ(Decide(m, 3.05, 5), 2);
  EXPECT_EQ(Decide(m, 3.05, 6), 3);
}

TEST(GraspHeuristics, CountRuleNeedsItsPairAmongTheNearest) {
  // 3 nearest, then 6, then 8: rule 3-8 does not fire with a window of 2, rule 3-6 does.
  const GraspModel m = ModelWith({{3, 3.0}, {6, 3.1}, {8, 3.3}});
  EXPECT_EQ(Decide(m, 3.02, 4), 6);
  // 4 nearest, 3 second: no rule has the pair 4-3.
  const GraspModel far = ModelWith({{4, 3.0}, {3, 3.1}, {8, 3.3}});
  EXPECT_EQ(Decide(far, 3.02, 30), 4);
  HeuristicConfig wide = DefaultHeuristics();
  wide.rank_window = 3;
  const GraspModel m2 = ModelWith({{3, 3.0}, {5, 3.1}, {8, 3.3}});
  EXPECT_EQ(Decide(m2, 3.02, 4, {}, DefaultHeuristics()), 3);
  EXPECT_EQ(Decide(m2, 3.02, 4, {}, wide), 8);
}

TEST(GraspHeuristics, Rule7v10FlipsAtTheConeBoundary) {
  const GraspModel m = ModelWith({{7, 7.0}, {10, 7.2}});
  // Fingers 29 degrees from the thumb-2 axis (300 deg): inside thumb-2's cone, 31 degrees from
  // the tripod's finger cones (0 and 240 deg): thumb-2 even though the nearest pattern is 7.
  const std::vector<ContactNormal> two = {PlaneNormal("thumb_distal", 120),
                                          PlaneNormal("index_distal", 329),
                                          PlaneNormal("middle_distal", 271)};
  EXPECT_EQ(Decide(m, 7.05, 3, two), 10);
  // Two more degrees: outside thumb-2's cone, inside the tripod's: tripod, even from 10.
  const std::vector<ContactNormal> three = {PlaneNormal("thumb_distal", 120),
                                            PlaneNormal("index_distal", 331),
                                            PlaneNormal("middle_distal", 269)};
  EXPECT_EQ(Decide(m, 7.15, 3, three), 7);
  EXPECT_EQ(Decide(m, 7.05, 3, three), 7);
  // Without normals the ranking decides.
  EXPECT_EQ(Decide(m, 7.15, 3, {}), 10);
}

TEST(GraspHeuristics, Rule5v2FlipsAtTheConeBoundary) {
  const GraspModel m = ModelWith({{5, 5.0}, {2, 5.2}});
  auto tilted = [](double deg) {  // from +y toward +z by deg
    return std::vector<ContactNormal>{
        {"thumb_distal", Eigen::Vector3d(0, std::cos(deg * kDeg), std::sin(deg * kDeg))},
        {"index_middle", Eigen::Vector3d(0, -std::cos(deg * kDeg), -std::sin(deg * kDeg))}};
  };
  // 34 deg: inside the side-opposition cone (35), 56 deg from the palm axis (cone 50).
  EXPECT_EQ(Decide(m, 5.05, 3, tilted(34)), 2);
  // 41 deg: outside the side cone, 49 deg from the palm axis: medium wrap (score 0.5 vs 0).
  EXPECT_EQ(Decide(m, 5.15, 3, tilted(41)), 5);
  // A wrap: palm, proximal phalanx and distal phalanx normals.
  const std::vector<ContactNormal> wrap = {
      {"palm", {0, 0, -1}}, {"index_proximal", {1, 0, -0.1}}, {"index_distal", {-0.3, 0, 0.95}}};
  EXPECT_EQ(Decide(m, 5.15, 13, wrap), 5);
}

TEST(GraspHeuristics, EqualConeScoresKeepTheNearestNeighbour) {
  const GraspModel m = ModelWith({{7, 7.0}, {10, 7.2}});
  // Only the thumb normal, shared by both: 7 scores 1/3, 10 scores 1/2: difference 0.17 > 0.1.
  const std::vector<ContactNormal> thumb = {PlaneNormal("thumb_distal", 120)};
  EXPECT_NEAR(ConeScore(DefaultHeuristics(), 7, thumb), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(ConeScore(DefaultHeuristics(), 10, thumb), 0.5, 1e-12);
  HeuristicConfig strict = DefaultHeuristics();
  strict.rules[4].min_score_margin = 0.2;
  EXPECT_EQ(Decide(m, 7.05, 1, thumb, strict), 7);
  EXPECT_EQ(Decide(m, 7.15, 1, thumb, strict), 10);
  EXPECT_EQ(Decide(m, 7.05, 1, thumb), 10);
}

TEST(GraspHeuristics, BadConfigsAreErrors) {
  Json j = HeuristicsToJson(DefaultHeuristics());
  j["rules"][0]["pair"] = {3, 12};
  EXPECT_THROW(HeuristicsFromJson(j, "h.json"), Error);
  j = HeuristicsToJson(DefaultHeuristics());
  j["rules"][0]["test"] = "magic";
  EXPECT_THROW(HeuristicsFromJson(j, "h.json"), Error);
  j = HeuristicsToJson(DefaultHeuristics());
  j["cones"].erase("10");
  EXPECT_THROW(HeuristicsFromJson(j, "h.json"), Error);  // a normals rule without cones
  j = HeuristicsToJson(DefaultHeuristics());
  j["cones"]["7"][0]["half_angle_deg"] = 0;
  EXPECT_THROW(HeuristicsFromJson(j, "h.json"), Error);
}

}  // namespace
}  // namespace pbdvr::grasp
