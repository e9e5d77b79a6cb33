#include "pbdvr/grasp/evaluation.h"

#include <gtest/gtest.h>

#include <fstream>

#include "pbdvr/core/error.h"
#include "testing/temp_dir.h"

namespace pbdvr::grasp {
namespace {

// Thesis table 5.3 (inexperienced users, 10 subjects x 4 trials per grasp): off-diagonal
// entries are the trials of the row grasp misclassified as the column grasp, as printed.
ConfusionMatrix ThesisTable53() {
  const int off[kNumGrasps][kNumGrasps] = {{0, 3, 1, 0, 0, 1, 0, 0, 0, 0, 0},   // 1
                                           {0, 0, 0, 0, 3, 0, 0, 1, 0, 0, 1},   // 2
                                           {0, 3, 0, 0, 3, 2, 0, 0, 2, 1, 0},   // 3
                                           {0, 0, 0, 0, 0, 3, 0, 0, 0, 0, 0},   // 4
                                           {0, 0, 8, 0, 0, 0, 0, 2, 0, 0, 3},   // 5
                                           {0, 0, 9, 0, 0, 0, 0, 0, 0, 0, 0},   // 6
                                           {0, 1, 0, 0, 0, 0, 0, 0, 0, 3, 0},   // 7
                                           {0, 0, 10, 1, 0, 1, 0, 0, 0, 0, 0},  // 8
                                           {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},   // 9
                                           {0, 0, 0, 0, 0, 0, 10, 0, 0, 0, 0},  // 10
                                           {0, 0, 0, 0, 3, 0, 0, 0, 0, 0, 0}};  // 11
  ConfusionMatrix m{};
  for (int r = 0; r < kNumGrasps; ++r) {
    int wrong = 0;
    for (int c = 0; c < kNumGrasps; ++c) {
      m[r][c] = off[r][c];
      wrong += off[r][c];
    }
    m[r][r] = 40 - wrong;
  }
  return m;
}

TEST(GraspEvaluation, ThesisTable53GivesTable52) {
  // Table 5.2 rates of the inexperienced users, in percent.
  const double per_grasp[kNumGrasps] = {87.5, 87.5, 72.5,  92.5, 67.5, 77.5,
                                        90.0, 70.0, 100.0, 75.0, 92.5};
  const auto rows = Rates(ThesisTable53());
  ASSERT_EQ(rows.size(), 14u);
  for (int c = 0; c < kNumGrasps; ++c) {
    EXPECT_EQ(rows[c].name, std::to_string(c + 1));
    EXPECT_EQ(rows[c].trials, 40);
    EXPECT_DOUBLE_EQ(rows[c].rate * 100.0, per_grasp[c]) << "grasp " << c + 1;
  }
  EXPECT_EQ(rows[11].name, "power");
  EXPECT_EQ(rows[11].correct, 163);
  EXPECT_DOUBLE_EQ(rows[11].rate, 0.815);  // table 5.2: 81.5%
  EXPECT_EQ(rows[12].name, "precision");
  EXPECT_EQ(rows[12].correct, 202);
  EXPECT_NEAR(rows[12].rate * 100, 84.2, 0.05);  // 84.17% printed as 84.2%
  EXPECT_EQ(rows[13].name, "overall");
  EXPECT_EQ(rows[13].trials, 440);
  EXPECT_EQ(rows[13].correct, 365);
  // 365/440 = 82.95%; the thesis prints 82.8%, which is the mean of the power and precision
  // rates (82.85%) cut to one decimal, not the pooled rate.
  EXPECT_NEAR(rows[13].rate * 100, 82.95, 0.01);
  EXPECT_NEAR((rows[11].rate + rows[12].rate) / 2 * 100, 82.8, 0.06);
}

TEST(GraspEvaluation, ConfusionCountsPredictions) {
  std::vector<Prediction> p = {{"a", 1, 3, 3}, {"a", 2, 3, 8}, {"b", 1, 8, 3}, {"b", 2, 8, 3}};
  const auto m = Confusion(p);
  EXPECT_EQ(m[2][2], 1);
  EXPECT_EQ(m[2][7], 1);
  EXPECT_EQ(m[7][2], 2);
  const auto rows = Rates(m);
  ASSERT_EQ(rows.size(), 5u);  // two grasps with trials, then power, precision, overall
  EXPECT_DOUBLE_EQ(rows[0].rate, 0.5);
  EXPECT_DOUBLE_EQ(rows[1].rate, 0.0);
  EXPECT_DOUBLE_EQ(rows[4].rate, 0.25);
}

TEST(GraspEvaluation, PredictionsCsvRoundTripAndErrors) {
  const pbdvr::testing::TempDir dir;
  const std::string path = dir.Path("pred.csv");
  std::vector<Prediction> p = {{"a", 1, 3, 3}, {"b", 7, 11, 5}};
  { std::ofstream(path) << PredictionsToCsv(p); }
  const auto back = ReadPredictionsCsv(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].subject, "b");
  EXPECT_EQ(back[1].trial, 7);
  EXPECT_EQ(back[1].label, 11);
  EXPECT_EQ(back[1].predicted, 5);
  { std::ofstream(path) << "subject,trial,label,predicted\na,1,3,12\n"; }
  EXPECT_THROW(ReadPredictionsCsv(path), Error);
  { std::ofstream(path) << "subject,trial,label\na,1,3\n"; }
  EXPECT_THROW(ReadPredictionsCsv(path), Error);
  { std::ofstream(path) << "subject,trial,label,predicted\na,1,medium_wrap,tripod\n"; }
  EXPECT_EQ(ReadPredictionsCsv(path)[0].predicted, 7);
}

}  // namespace
}  // namespace pbdvr::grasp
