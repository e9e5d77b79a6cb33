#include "pbdvr/stats/regression.h"

#include <vector>

#include <gtest/gtest.h>

namespace pbdvr::stats {
namespace {

TEST(FitLine, AnscombeFirstSet) {
  // Anscombe (1973), set I: y = 3.00 + 0.500 x, r^2 = 0.667, SE(b) = 0.118, SE(a) = 1.125.
  const std::vector<double> x = {10, 8, 13, 9, 11, 14, 6, 4, 12, 7, 5};
  const std::vector<double> y = {8.04, 6.95, 7.58, 8.81, 8.33, 9.96, 7.24, 4.26, 10.84, 4.82, 5.68};
  const LineFit fit = FitLine(x, y);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit.slope, 0.5001, 1e-4);
  EXPECT_NEAR(fit.intercept, 3.0001, 1e-4);
  EXPECT_NEAR(fit.r2, 0.6665, 1e-4);
  EXPECT_NEAR(fit.slope_half_width, 2.2622 * 0.1179, 1e-3);
  EXPECT_NEAR(fit.intercept_half_width, 2.2622 * 1.1247, 1e-3);
}

TEST(FitLine, ExactLine) {
  const std::vector<double> x = {1, 2, 3, 4};
  const std::vector<double> y = {3, 5, 7, 9};
  const LineFit fit = FitLine(x, y);
  EXPECT_NEAR(fit.slope, 2.0, 1e-12);
  EXPECT_NEAR(fit.intercept, 1.0, 1e-12);
  EXPECT_NEAR(fit.r2, 1.0, 1e-12);
  EXPECT_NEAR(fit.slope_half_width, 0.0, 1e-9);
}

TEST(FitLine, TwoPointsHaveNoIntervals) {
  const LineFit fit = FitLine(std::vector<double>{1, 2}, std::vector<double>{1, 3});
  ASSERT_TRUE(fit.ok());
  EXPECT_FALSE(fit.has_intervals());
  EXPECT_NEAR(fit.slope, 2.0, 1e-12);
}

TEST(FitLine, Degenerate) {
  EXPECT_EQ(FitLine(std::vector<double>{1}, std::vector<double>{1}).status,
            LineFit::Status::kTooFewPoints);
  EXPECT_EQ(FitLine(std::vector<double>{2, 2, 2}, std::vector<double>{1, 2, 3}).status,
            LineFit::Status::kConstantX);
}

}  // namespace
}  // namespace pbdvr::stats
