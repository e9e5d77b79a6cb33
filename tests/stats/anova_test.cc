#include "pbdvr/stats/anova.h"

#include <gtest/gtest.h>

namespace pbdvr::stats {
namespace {

TEST(OneWayAnova, TextbookExample) {
  // The worked example of Wikipedia's "One-way analysis of variance": SS_between = 84,
  // SS_within = 68, F(2, 15) = 9.26, p = 0.0024.
  const std::vector<std::vector<double>> groups = {
      {6, 8, 4, 5, 3, 4}, {8, 12, 9, 11, 6, 8}, {13, 9, 11, 8, 7, 12}};
  const AnovaResult r = OneWayAnova(groups);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.ss_between, 84.0, 1e-9);
  EXPECT_NEAR(r.ss_within, 68.0, 1e-9);
  EXPECT_EQ(r.df_between, 2);
  EXPECT_EQ(r.df_within, 15);
  EXPECT_NEAR(r.f, 9.264706, 1e-5);
  EXPECT_NEAR(r.p_value, 0.0024, 1e-4);
}

TEST(OneWayAnova, UnequalGroupSizesMatchHandComputation) {
  // Group means 2, 5; grand mean 3.8: SSB = 2*(1.8)^2 + 3*(1.2)^2 = 10.8, SSW = 2 + 2 = 4,
  // F(1, 3) = 10.8 / (4/3) = 8.1.
  const AnovaResult r = OneWayAnova({{1, 3}, {4, 5, 6}});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.f, 8.1, 1e-12);
  EXPECT_EQ(r.df_within, 3);
}

TEST(FDistribution, TabulatedQuantiles) {
  // Upper 5% and 1% points from a printed F table.
  EXPECT_NEAR(FQuantile(0.95, 2, 15), 3.68, 5e-3);
  EXPECT_NEAR(FQuantile(0.95, 3, 30), 2.92, 5e-3);
  EXPECT_NEAR(FQuantile(0.95, 1, 10), 4.96, 5e-3);
  EXPECT_NEAR(FQuantile(0.99, 2, 15), 6.36, 5e-3);
  EXPECT_NEAR(FQuantile(0.99, 4, 20), 4.43, 5e-3);
  // And the tail at a tabulated point is the table's probability.
  EXPECT_NEAR(FUpperTail(3.68, 2, 15), 0.05, 1e-3);
  EXPECT_NEAR(FUpperTail(4.43, 4, 20), 0.01, 5e-4);
}

TEST(OneWayAnova, DegenerateInputsGiveStatusNotNaN) {
  EXPECT_EQ(OneWayAnova({{1, 2, 3}}).status, AnovaResult::Status::kTooFewGroups);
  EXPECT_EQ(OneWayAnova({{1, 2, 3}, {}}).status, AnovaResult::Status::kTooFewGroups);
  EXPECT_EQ(OneWayAnova({{1}, {2}}).status, AnovaResult::Status::kTooFewSamples);
  EXPECT_EQ(OneWayAnova({{2, 2}, {3, 3}}).status, AnovaResult::Status::kNoWithinVariance);
  EXPECT_NE(OneWayAnova({{2, 2}, {3, 3}}).Summary().find("undefined"), std::string::npos);
}

TEST(OneWayAnova, IdenticalGroupsGiveFZero) {
  const AnovaResult r = OneWayAnova({{1, 2, 3}, {1, 2, 3}});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.f, 0.0, 1e-12);
  EXPECT_NEAR(r.p_value, 1.0, 1e-12);
}

}  // namespace
}  // namespace pbdvr::stats
