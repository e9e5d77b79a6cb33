#include "pbdvr/stats/descriptive.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"

namespace pbdvr::stats {
namespace {

TEST(Summarize, HandComputed) {
  // Mean 5, squared deviations 9+1+1+9 = 20, SD sqrt(20/3).
  const std::vector<double> v = {2, 4, 6, 8};
  const Summary s = Summarize(v);
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.sd, std::sqrt(20.0 / 3.0), 1e-12);
}

TEST(Summarize, LargeOffsetKeepsPrecision) {
  const std::vector<double> v = {1e9 + 1, 1e9 + 2, 1e9 + 3};
  EXPECT_NEAR(Summarize(v).sd, 1.0, 1e-6);
}

TEST(Summarize, EmptyAndSingle) {
  EXPECT_FALSE(Summarize(std::vector<double>{}).has_mean());
  const Summary one = Summarize(std::vector<double>{3.5});
  EXPECT_TRUE(one.has_mean());
  EXPECT_FALSE(one.has_sd());
  EXPECT_FALSE(MeanConfidenceInterval(std::vector<double>{3.5}).valid);
}

TEST(Summarize, RejectsNaN) {
  EXPECT_THROW(Summarize(std::vector<double>{1.0, std::numeric_limits<double>::quiet_NaN()}),
               Error);
}

TEST(StudentT, TabulatedQuantiles) {
  // Two-sided 95% critical values from a printed t table.
  EXPECT_NEAR(StudentTQuantile(0.975, 9), 2.262, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 19), 2.093, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.995, 4), 4.604, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.95, 30), 1.697, 5e-4);
}

TEST(MeanConfidenceInterval, HandComputed) {
  // n = 4, mean 5, sd sqrt(20/3): half width t(0.975, 3) * sd / 2 = 3.182 * 2.582 / 2.
  const std::vector<double> v = {2, 4, 6, 8};
  const ConfidenceInterval ci = MeanConfidenceInterval(v, 0.95);
  ASSERT_TRUE(ci.valid);
  EXPECT_NEAR(ci.half_width, 3.1824 * std::sqrt(20.0 / 3.0) / 2.0, 1e-3);
  EXPECT_NEAR(ci.lower(), 5.0 - ci.half_width, 1e-12);
}

}  // namespace
}  // namespace pbdvr::stats
