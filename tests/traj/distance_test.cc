#include "pbdvr/traj/distance.h"

#include <algorithm>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/core/random.h"
#include "pbdvr/traj/distance_kernels.h"

namespace pbdvr::traj {
namespace {

Path3 RandomPath(Rng& rng, int n) {
  Path3 p;
  for (int i = 0; i < n; ++i) p.push_back(rng.NormalVector3());
  return p;
}

// Minimal cumulative cost over every monotone warping path, by exhaustive recursion.
double BruteForceDtwCost(const Path3& a, const Path3& b, size_t i, size_t j) {
  const double cost = (a[i] - b[j]).norm();
  if (i == 0 && j == 0) return cost;
  double best = std::numeric_limits<double>::infinity();
  if (i > 0) best = std::min(best, BruteForceDtwCost(a, b, i - 1, j));
  if (j > 0) best = std::min(best, BruteForceDtwCost(a, b, i, j - 1));
  if (i > 0 && j > 0) best = std::min(best, BruteForceDtwCost(a, b, i - 1, j - 1));
  return cost + best;
}

TEST(MeanPointDistance, ConstantOffsetGivesItsLength) {
  Rng rng(3);
  Path3 a = RandomPath(rng, 17), b = a;
  const Eigen::Vector3d offset(0.03, -0.04, 0.0);  // 5 cm
  for (auto& p : b) p += offset;
  EXPECT_NEAR(MeanPointDistance(a, b), 0.05, 1e-15);
  EXPECT_EQ(MeanPointDistance(a, a), 0.0);
}

TEST(MeanPointDistance, HandComputed) {
  // Point distances 0, 1 and 5 (a 3-4-5 triangle): mean 2.
  Path3 a = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  Path3 b = {{0, 0, 0}, {1, 0, 0}, {3, 4, 0}};
  EXPECT_DOUBLE_EQ(MeanPointDistance(a, b), 2.0);
}

TEST(MeanPointDistance, UnequalLengthsAndEmptyAreErrors) {
  Path3 a = {{0, 0, 0}, {1, 1, 1}}, b = {{0, 0, 0}};
  EXPECT_THROW(MeanPointDistance(a, b), Error);
  EXPECT_THROW(MeanPointDistance({}, {}), Error);
  EXPECT_THROW(DistanceMatrix({}, {a, b}), Error);
}

TEST(DtwDistance, MatchesBruteForceRecursion) {
  Rng rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = static_cast<int>(rng.UniformInt(1, 6));
    const int m = static_cast<int>(rng.UniformInt(1, 6));
    const Path3 a = RandomPath(rng, n), b = RandomPath(rng, m);
    const double expected = BruteForceDtwCost(a, b, n - 1, m - 1) / (0.5 * (n + m));
    EXPECT_NEAR(DtwDistance(a, b), expected, 1e-12) << n << "x" << m;
    EXPECT_NEAR(DtwDistance(b, a), expected, 1e-12);
  }
}

TEST(DtwDistance, EqualsEq41OnAConstantOffsetAndIgnoresRepeats) {
  Rng rng(5);
  Path3 a = RandomPath(rng, 12), b = a;
  for (auto& p : b) p += Eigen::Vector3d(0, 0, 1e-3);  // far smaller than the point spacing
  EXPECT_NEAR(DtwDistance(a, b), MeanPointDistance(a, b), 1e-12);
  // The same path with each sample repeated twice warps onto it at zero cost.
  Path3 slow;
  for (const auto& p : a) slow.insert(slow.end(), {p, p});
  EXPECT_EQ(DtwDistance(a, slow), 0.0);
}

TEST(DistanceMatrix, SymmetricWithZeroDiagonal) {
  Rng rng(7);
  std::vector<Path3> paths;
  for (int i = 0; i < 5; ++i) paths.push_back(RandomPath(rng, 9));
  for (const DistanceMetric metric : {DistanceMetric::kMean, DistanceMetric::kDtw}) {
    DistanceOptions o;
    o.metric = metric;
    const Eigen::MatrixXd d = DistanceMatrix(o, paths);
    ASSERT_EQ(d.rows(), 5);
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(d(i, i), 0.0);
      for (int j = 0; j < 5; ++j) {
        EXPECT_EQ(d(i, j), d(j, i));
        if (i != j) {
          EXPECT_DOUBLE_EQ(d(i, j), PathDistance(o, paths[i], paths[j]));
        }
      }
    }
  }
  DistanceOptions bad;
  bad.metric = static_cast<DistanceMetric>(7);  // no such metric
  EXPECT_FALSE(bad.Check().empty());
  EXPECT_THROW(DistanceMatrix(bad, paths), Error);
}

TEST(DistanceMatrix, FastEq41EqualsThePlainPairLoopBitForBit) {
  // 37 paths: blocks of 8 lanes and tiles of 4 rows both end part-way.
  Rng rng(9);
  std::vector<Path3> paths;
  for (int i = 0; i < 37; ++i) paths.push_back(RandomPath(rng, 23));
  paths.push_back(paths[5]);  // an exact duplicate: distance 0
  const int m = static_cast<int>(paths.size());
  const Eigen::MatrixXd d = DistanceMatrix({}, paths);
  for (int i = 0; i < m; ++i) {
    EXPECT_EQ(d(i, i), 0.0);
    for (int j = i + 1; j < m; ++j) {
      EXPECT_EQ(d(i, j), MeanPointDistance(paths[i], paths[j])) << i << "," << j;
      EXPECT_EQ(d(j, i), d(i, j));
    }
  }
  EXPECT_EQ(d(5, m - 1), 0.0);
  // Every instruction-set variant this CPU runs gives the same bits.
  const PackedPaths packed = PackPaths(paths);
  for (const auto& [name, kernel] : AvailableMeanRowKernels()) {
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(m, m);
    for (int first = 0; first < m; first += static_cast<int>(kRowTile)) {
      double* out[kRowTile] = {};
      for (int r = 0; r < static_cast<int>(kRowTile) && first + r < m; ++r) {
        out[r] = k.col(first + r).data();
      }
      kernel(packed, static_cast<size_t>(first), out);
    }
    for (int i = 0; i < m; ++i) {
      for (int j = i + 1; j < m; ++j) ASSERT_EQ(k(j, i), d(i, j)) << name << " " << i << "," << j;
    }
  }
}

TEST(DistanceMatrix, SameBitsForAnyThreadCount) {
  Rng rng(10);
  std::vector<Path3> paths, short_paths;
  for (int i = 0; i < 41; ++i) paths.push_back(RandomPath(rng, 30));
  for (int i = 0; i < 12; ++i) short_paths.push_back(RandomPath(rng, 3 + i % 5));
  DistanceOptions dtw;
  dtw.metric = DistanceMetric::kDtw;
  SetDefaultThreads(1);
  const Eigen::MatrixXd mean1 = DistanceMatrix({}, paths), dtw1 = DistanceMatrix(dtw, short_paths);
  SetDefaultThreads(3);
  const Eigen::MatrixXd mean3 = DistanceMatrix({}, paths), dtw3 = DistanceMatrix(dtw, short_paths);
  SetDefaultThreads(0);
  EXPECT_EQ(mean1, mean3);
  EXPECT_EQ(dtw1, dtw3);
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 12; ++j) {
      EXPECT_EQ(dtw1(i, j), i == j ? 0.0 : DtwDistance(short_paths[i], short_paths[j]));
    }
  }
}

}  // namespace
}  // namespace pbdvr::traj
