// Any taxonomy, any subset of it, any glove layout, and the glove-angle plausibility check.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "pbdvr/core/error.h"
#include "pbdvr/grasp/classifier.h"
#include "pbdvr/grasp/evaluation.h"
#include "pbdvr/grasp/glove_plausibility.h"
#include "pbdvr/grasp/taxonomy_file.h"
#include "test_util.h"

namespace pbdvr::grasp {
namespace {

using testing::RandomSet;

std::string Repo(const std::string& rel) { return std::string(PBDVR_SOURCE_DIR) + "/" + rel; }

// A small custom taxonomy with labels that are not 1..N.
Json CustomJson() {
  return Json::parse(R"({"format": "pbdvr grasp taxonomy", "name": "kitchen",
    "classes": [{"label": 40, "name": "mug_handle", "title": "Mug Handle", "type": "power"},
                {"label": 7, "name": "pen_tripod", "title": "Pen", "type": "precision"},
                {"label": 13, "name": "key_lateral", "type": "intermediate"}],
    "heuristics": {"rules": [{"pair": [40, 13], "test": "contacts_greater_than",
                              "threshold": 4}]}})");
}

// Labelled postures of `labels`, each class centred at 0.1 * (its rank + 1) on every joint.
PostureSet SetOf(const std::vector<int>& labels, uint64_t seed, int per_class, double noise,
                 const Taxonomy& taxonomy, JointMask joints = kJoints22) {
  Rng rng(seed);
  PostureSet set;
  set.source = "mem";
  set.taxonomy = taxonomy;
  set.joints = joints;
  int trial = 0;
  for (size_t i = 0; i < labels.size(); ++i) {
    for (int k = 0; k < per_class; ++k) {
      Posture p = testing::MakePosture("s", ++trial, labels[i], 0.0);
      for (int j = 0; j < kNumJointSlots; ++j) {
        p.angles_rad[j] = HasJoint(joints, j) ? 0.1 * (i + 1) + rng.Normal(0.0, noise) : 0.0;
      }
      set.postures.push_back(p);
    }
  }
  return set;
}

// Brute-force 1-NN over the set's joints, written without the classifier: lower label on ties.
int NearestLabel(const PostureSet& train, const Posture& q) {
  double best = std::numeric_limits<double>::infinity();
  int label = 0;
  for (const auto& t : train.postures) {
    double d = 0;
    for (int j = 0; j < kNumJointSlots; ++j) {
      if (HasJoint(train.joints, j)) d += std::pow(t.angles_rad[j] - q.angles_rad[j], 2);
    }
    if (d < best || (d == best && t.label < label)) {
      best = d;
      label = t.label;
    }
  }
  return label;
}

void ExpectOneNearestNeighbour(const PostureSet& train, const PostureSet& test) {
  GraspTrainOptions o;
  o.features = "all";
  o.patterns = PatternKind::kAll;
  const GraspModel model = TrainGraspModel(o, train).model;
  GraspClassifyOptions c;
  c.use_heuristics = false;
  const auto r = ClassifyPostures(c, model, test);
  int wrong = 0;
  for (size_t i = 0; i < test.postures.size(); ++i) {
    EXPECT_EQ(r.predictions[i].predicted, NearestLabel(train, test.postures[i])) << i;
    wrong += r.predictions[i].predicted != test.postures[i].label;
  }
  EXPECT_GT(wrong, 0);  // hard enough that 1-NN errs: the agreement is not trivial
}

void ExpectSameHeuristics(const HeuristicConfig& d, const HeuristicConfig& f) {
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

TEST(GraspTaxonomy, ShippedThesisFileIsTheBuiltInOne) {
  const TaxonomyFile f = LoadTaxonomy(Repo("datasets/taxonomies/thesis11.json"));
  EXPECT_TRUE(f.taxonomy.IsThesis());
  EXPECT_EQ(f.taxonomy.name, "thesis");
  ASSERT_TRUE(f.has_heuristics);
  ExpectSameHeuristics(f.heuristics, DefaultHeuristics());
}

TEST(GraspTaxonomy, ShippedCutkosky16HoldsTheThesisElevenAndFiveMore) {
  const TaxonomyFile f = LoadTaxonomy(Repo("datasets/taxonomies/cutkosky16.json"));
  ASSERT_EQ(f.taxonomy.classes.size(), 16u);
  for (const auto& g : ThesisTaxonomy().classes) {
    const GraspInfo* c = f.taxonomy.Find(g.label);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->name, g.name);
    EXPECT_EQ(c->type, g.type);
  }
  EXPECT_EQ(f.taxonomy.Get(12).type, "precision");  // the precision circular disk
  for (int l = 13; l <= 16; ++l) EXPECT_EQ(f.taxonomy.Get(l).type, "power") << l;
  ExpectSameHeuristics(f.heuristics, DefaultHeuristics());
}

TEST(GraspTaxonomy, CustomFileParsesAndBadFilesNameTheField) {
  const TaxonomyFile f = TaxonomyFromJson(CustomJson(), "k.json");
  ASSERT_EQ(f.taxonomy.classes.size(), 3u);
  EXPECT_EQ(f.taxonomy.classes[0].label, 7);  // sorted by label
  EXPECT_EQ(f.taxonomy.Parse("mug_handle"), 40);
  EXPECT_EQ(f.taxonomy.Parse("40"), 40);
  EXPECT_EQ(f.taxonomy.Parse("5"), 0);
  EXPECT_EQ(f.taxonomy.Get(13).title, "key_lateral");  // title defaults to the name
  ASSERT_TRUE(f.has_heuristics);
  auto expect_error = [](Json j, const std::string& needle) {
    try {
      TaxonomyFromJson(j, "k.json");
      ADD_FAILURE() << "no error for " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  Json j = CustomJson();
  j["classes"][1]["label"] = 40;
  expect_error(j, "label 40 appears twice");
  j = CustomJson();
  j["classes"][0]["type"] = "strong";
  expect_error(j, "classes[0]");
  j = CustomJson();
  j["classes"][0]["name"] = "12";
  expect_error(j, "'name'");
  j = CustomJson();
  j["heuristics"]["rules"][0]["pair"] = {40, 3};
  expect_error(j, "not in taxonomy 'kitchen'");
  expect_error(Json::parse(R"({"name": "x", "classes": []})"), "pbdvr grasp taxonomy");
}

TEST(GraspTaxonomy, FiveClassSubsetOfTheThesisEqualsBruteForce) {
  const std::vector<int> five = {1, 3, 5, 8, 10};
  const PostureSet train = SetOf(five, 3, 5, 0.25, ThesisTaxonomy());
  const PostureSet test = SetOf(five, 4, 6, 0.25, ThesisTaxonomy());
  const GraspModel m = TrainGraspModel({}, train).model;
  EXPECT_EQ(m.classes, five);
  ExpectOneNearestNeighbour(train, test);
}

TEST(GraspTaxonomy, CustomTaxonomyTrainsClassifiesAndRoundTrips) {
  const TaxonomyFile f = TaxonomyFromJson(CustomJson(), "k.json");
  const PostureSet train = SetOf({40, 7, 13}, 5, 6, 0.2, f.taxonomy);
  const PostureSet test = SetOf({40, 7, 13}, 6, 8, 0.2, f.taxonomy);
  ExpectOneNearestNeighbour(train, test);
  const GraspModel m = TrainGraspModel({.features = "all"}, train).model;
  const GraspModel back = GraspModelFromJson(GraspModelToJson(m), "m.json");
  EXPECT_TRUE(back.taxonomy.SameClasses(f.taxonomy));
  EXPECT_EQ(back.classes, (std::vector<int>{7, 13, 40}));
  // Test labels of another taxonomy are refused.
  PostureSet thesis_test = SetOf({1, 2}, 7, 2, 0.1, ThesisTaxonomy());
  EXPECT_THROW(ClassifyPostures({}, m, thesis_test), Error);
  // The taxonomy's own rule (40-13 by contact count): classes at 0.1 (40), 0.2 (13), 0.3 (7).
  const GraspModel line =
      TrainGraspModel({.features = "all"}, SetOf({40, 13, 7}, 8, 2, 0.0, f.taxonomy)).model;
  PostureSet near40 = SetOf({40}, 9, 3, 0.0, f.taxonomy);
  for (auto& p : near40.postures) p.angles_rad.fill(0.12);
  near40.postures[0].contacts = 2;  // <= 4: the second of the pair
  near40.postures[1].contacts = 6;  // > 4: the first
  const auto r = ClassifyPostures({}, line, near40, &f.heuristics);
  EXPECT_EQ(r.predictions[0].predicted, 13);
  EXPECT_EQ(r.predictions[1].predicted, 40);
  EXPECT_EQ(r.predictions[2].predicted, 40);  // contacts unknown: the ranking decides
  // Without the taxonomy's rules a custom taxonomy has none.
  EXPECT_EQ(ClassifyPostures({}, line, near40).predictions[0].predicted, 40);
}

TEST(GraspTaxonomy, EighteenAndTwentyThreeAngleGloves) {
  // 18 sensors: no DIP columns in the CSV; the model uses the 18 joints.
  const PostureSet train18 = SetOf({1, 2, 4}, 9, 5, 0.25, ThesisTaxonomy(), kJoints18);
  const PostureSet test18 = SetOf({1, 2, 4}, 10, 6, 0.25, ThesisTaxonomy(), kJoints18);
  ExpectOneNearestNeighbour(train18, test18);
  const GraspModel m18 = TrainGraspModel({.features = "all"}, train18).model;
  EXPECT_EQ(m18.joints.size(), 18u);
  // 23 angles: index_abduction is a feature too.
  const PostureSet train23 = SetOf({1, 2, 4}, 11, 5, 0.25, ThesisTaxonomy(), kJoints23);
  const GraspModel m23 = TrainGraspModel({.features = "all"}, train23).model;
  EXPECT_EQ(m23.joints.size(), 23u);
  ExpectOneNearestNeighbour(train23, SetOf({1, 2, 4}, 12, 6, 0.25, ThesisTaxonomy(), kJoints23));
  // A 22-joint model on 18-sensor data names the DIP joints it lacks.
  try {
    ClassifyPostures({.use_heuristics = false}, m23, test18);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("index_dip, middle_dip, ring_dip, pinky_dip, "
                                         "index_abduction"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(TrainGraspModel({.features = "index_dip,thumb_ip"}, train18), Error);
}

TEST(GraspTaxonomy, CsvLayoutsByColumnName) {
  // An 18-sensor CSV in a shuffled column order, and a 23-angle one.
  std::string h18 = "label,trial,subject";
  std::string row18 = "hook,1,a";
  for (int j = kNumJoints - 1; j >= 0; --j) {
    if (!HasJoint(kJoints18, j)) continue;
    h18 += "," + std::string(JointNames()[j]);
    row18 += "," + std::to_string(0.01 * j);
  }
  const PostureSet s18 = ParsePosturesCsv(h18 + "\n" + row18 + "\n", "p18.csv");
  EXPECT_EQ(s18.joints, kJoints18);
  EXPECT_DOUBLE_EQ(s18.postures[0].angles_rad[20], 0.2);
  std::string h23 = "subject,trial,label", row23 = "a,1,2";
  for (int j = 0; j < kNumJointSlots; ++j) {
    h23 += "," + std::string(JointNames()[j]);
    row23 += "," + std::to_string(-0.01 * j);
  }
  const PostureSet s23 = ParsePosturesCsv(h23 + "\n" + row23 + "\n", "p23.csv");
  EXPECT_EQ(s23.joints, kJoints23);
  EXPECT_DOUBLE_EQ(s23.postures[0].angles_rad[22], -0.22);
  // Two of four DIP columns: neither layout; the error names the missing ones.
  std::string bad = h18 + ",index_dip,middle_dip";
  try {
    ParsePosturesCsv(bad + "\n" + row18 + ",0,0\n", "bad.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing joint column(s): ring_dip, pinky_dip"),
              std::string::npos)
        << e.what();
  }
}

std::string Csv22(const std::vector<double>& first_joint_values) {
  std::string text = "subject,trial,label";
  for (int j = 0; j < kNumJoints; ++j) text += "," + std::string(JointNames()[j]);
  text += "\n";
  int trial = 0;
  for (double v : first_joint_values) {
    text += "a," + std::to_string(++trial) + ",1," + std::to_string(v);
    for (int j = 1; j < kNumJoints; ++j) text += ",0.3";
    text += "\n";
  }
  return text;
}

TEST(GlovePlausibility, RawRadiansOfRealGlovesPass) {
  // Raw CyberGlove flexion reaches -2.5 rad with the other sign convention; pi is a bound.
  const PostureSet s = ParsePosturesCsv(Csv22({-2.5, 1.9, -1.2, 3.4}), "raw.csv");
  EXPECT_EQ(s.postures.size(), 4u);
}

TEST(GlovePlausibility, DegreesAreRefusedWithAHint) {
  try {
    ParsePosturesCsv(Csv22({10, 45, 80}), "deg.csv");
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("deg.csv:2: field 'thumb_rotation'"), std::string::npos) << m;
    EXPECT_NE(m.find("--angle-units deg"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  PostureReadOptions o;
  o.angle_units = "deg";
  const PostureSet s = ParsePosturesCsv(Csv22({10, 45, 80}), "deg.csv", o);
  EXPECT_NEAR(s.postures[1].angles_rad[0], std::numbers::pi / 4, 1e-15);
  EXPECT_NEAR(s.postures[1].angles_rad[1], 0.3 * std::numbers::pi / 180, 1e-15);
  o = {};
  o.plausibility_check = false;
  EXPECT_DOUBLE_EQ(ParsePosturesCsv(Csv22({10, 45}), "deg.csv", o).postures[1].angles_rad[0], 45);
}

TEST(GlovePlausibility, ASpreadOverAFullTurnIsRefused) {
  PostureSet s = SetOf({1}, 1, 2, 0.0, ThesisTaxonomy());
  s.postures[0].angles_rad[4] = -3.2;
  s.postures[1].angles_rad[4] = 3.2;  // each below 3.5, together 6.4 rad > 2 pi
  s.postures[1].source_line = 3;
  try {
    CheckGloveAnglesPlausible(s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("field 'index_mcp'"), std::string::npos) << e.what();
  }
  s.postures[1].angles_rad[4] = 2.9;
  EXPECT_NO_THROW(CheckGloveAnglesPlausible(s));
}

TEST(GraspEvaluation, ConfusionListsTheClassesPresent) {
  const std::vector<Prediction> p = {
      {"a", 1, 40, 40}, {"a", 2, 40, 7}, {"a", 3, 13, 13}, {"a", 4, 13, 13}, {"a", 5, 7, 7}};
  const ClassConfusion c = ConfusionOfPresent(p);
  EXPECT_EQ(c.labels, (std::vector<int>{7, 13, 40}));
  EXPECT_EQ(c.counts[2][0], 1);  // true 40, predicted 7
  EXPECT_EQ(c.counts[1][1], 2);
  const auto rows = Rates(c, TaxonomyFromJson(CustomJson(), "k.json").taxonomy);
  // 7, 13, 40, then power (40), precision (7), intermediate (13), overall.
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[2].name, "40");
  EXPECT_DOUBLE_EQ(rows[2].rate, 0.5);
  EXPECT_EQ(rows[5].name, "intermediate");
  EXPECT_EQ(rows[5].trials, 2);
  EXPECT_EQ(rows[6].correct, 4);
}

}  // namespace
}  // namespace pbdvr::grasp
