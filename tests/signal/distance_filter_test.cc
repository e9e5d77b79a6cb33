#include "pbdvr/signal/distance_filter.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"

namespace pbdvr::signal {
namespace {

Eigen::MatrixXd RandomWalk(int n, double step, uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd p(n, 3);
  p.row(0).setZero();
  for (int i = 1; i < n; ++i) {
    for (int c = 0; c < 3; ++c) p(i, c) = p(i - 1, c) + rng.Normal(0.0, step);
  }
  return p;
}

TEST(DistanceFilter, KeepsEndpointsAndOrderAndSpacing) {
  const Eigen::MatrixXd p = RandomWalk(500, 0.002, 7);
  DistanceFilterOptions opt;
  opt.min_distance_m = 0.01;
  const std::vector<int> kept = DistanceFilterIndices(opt, p);
  ASSERT_GE(kept.size(), 2u);
  EXPECT_LT(kept.size(), 500u);
  EXPECT_EQ(kept.front(), 0);
  EXPECT_EQ(kept.back(), 499);
  for (size_t i = 1; i < kept.size(); ++i) EXPECT_LT(kept[i - 1], kept[i]);
  // Every accepted sample but the forced last one is at least the threshold from the previous
  // accepted one, and every dropped sample is closer than it to the accepted one before it.
  for (size_t i = 1; i + 1 < kept.size(); ++i) {
    EXPECT_GE((p.row(kept[i]) - p.row(kept[i - 1])).norm(), 0.01);
  }
  size_t k = 0;
  for (int s = 0; s < 499; ++s) {
    if (k + 1 < kept.size() && kept[k + 1] == s) ++k;
    if (kept[k] != s) {
      EXPECT_LT((p.row(s) - p.row(kept[k])).norm(), 0.01) << s;
    }
  }
  const Eigen::MatrixXd f = DistanceFilter(opt, p);
  ASSERT_EQ(f.rows(), static_cast<Eigen::Index>(kept.size()));
  for (size_t i = 0; i < kept.size(); ++i) EXPECT_EQ(f.row(i), p.row(kept[i]));
}

TEST(DistanceFilter, ZeroThresholdKeepsEverything) {
  const Eigen::MatrixXd p = RandomWalk(50, 0.01, 3);
  EXPECT_EQ(DistanceFilter(DistanceFilterOptions{}, p), p);
}

TEST(DistanceFilter, StationaryKeepsFirstAndLast) {
  const Eigen::MatrixXd p = Eigen::MatrixXd::Ones(20, 3);
  DistanceFilterOptions opt;
  opt.min_distance_m = 0.001;
  EXPECT_EQ(DistanceFilterIndices(opt, p), (std::vector<int>{0, 19}));
}

TEST(DistanceFilter, DegenerateInputs) {
  DistanceFilterOptions opt;
  opt.min_distance_m = 0.1;
  EXPECT_TRUE(DistanceFilterIndices(opt, Eigen::MatrixXd(0, 3)).empty());
  EXPECT_EQ(DistanceFilterIndices(opt, Eigen::MatrixXd::Zero(1, 3)), std::vector<int>{0});
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(4, 3);
  bad(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(DistanceFilterIndices(opt, bad), Error);
  opt.min_distance_m = -1.0;
  EXPECT_FALSE(opt.Check().empty());
  EXPECT_THROW(DistanceFilterIndices(opt, Eigen::MatrixXd::Zero(4, 3)), Error);
}

}  // namespace
}  // namespace pbdvr::signal
