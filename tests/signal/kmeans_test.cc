// The accelerated k-means (Hamerly's bounds, parallel attempts) against the plain algorithm
// written out here: every point compared with every centre in every iteration.

#include "pbdvr/signal/kmeans.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "pbdvr/core/parallel.h"
#include "pbdvr/core/random.h"
#include "pbdvr/signal/vq.h"

namespace pbdvr::signal {
namespace {

struct Plain {
  Eigen::MatrixXd centers;
  std::vector<int> labels;
  int iterations = 0;
  bool converged = false;
};

// Nearest centre by a full scan, ties to the lower index.
int PlainNearest(const Eigen::MatrixXd& x, Eigen::Index i, const Eigen::MatrixXd& c) {
  int best = 0;
  double best_d = 0.0;
  for (Eigen::Index j = 0; j < c.rows(); ++j) {
    double d = 0.0;
    for (Eigen::Index k = 0; k < x.cols(); ++k) d += (x(i, k) - c(j, k)) * (x(i, k) - c(j, k));
    if (j == 0 || d < best_d) best = static_cast<int>(j), best_d = d;
  }
  return best;
}

// Lloyd's loop of kmeans.h, literally.
Plain PlainLloyd(const Eigen::MatrixXd& x, Eigen::MatrixXd c, int max_iterations, double eps) {
  Plain p;
  p.labels.resize(static_cast<size_t>(x.rows()));
  for (Eigen::Index i = 0; i < x.rows(); ++i) p.labels[i] = PlainNearest(x, i, c);
  for (int it = 1; it <= max_iterations; ++it) {
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(c.rows(), c.cols());
    std::vector<int> counts(static_cast<size_t>(c.rows()), 0);
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      for (Eigen::Index k = 0; k < x.cols(); ++k) sums(p.labels[i], k) += x(i, k);
      ++counts[p.labels[i]];
    }
    double max_move = 0.0;
    for (Eigen::Index j = 0; j < c.rows(); ++j) {
      if (counts[j] == 0) continue;
      double move = 0.0;
      for (Eigen::Index k = 0; k < c.cols(); ++k) {
        const double v = sums(j, k) / counts[j];
        move += (c(j, k) - v) * (c(j, k) - v);
        c(j, k) = v;
      }
      max_move = std::max(max_move, std::sqrt(move));
    }
    p.iterations = it;
    if (max_move == 0.0) {
      p.converged = true;
      break;
    }
    int changed = 0;
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      const int l = PlainNearest(x, i, c);
      changed += l != p.labels[i];
      p.labels[i] = l;
    }
    if (changed == 0) {
      p.converged = true;
      break;
    }
    if (max_move <= eps) break;
  }
  p.centers = c;
  return p;
}

// Overlapping Gaussian blobs: a genuine k-means problem with many reassignments.
Eigen::MatrixXd Blobs(int n, int dim, int blobs, double spread, uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd centers(blobs, dim), x(n, dim);
  for (int b = 0; b < blobs; ++b) {
    for (int k = 0; k < dim; ++k) centers(b, k) = rng.Uniform(0.0, 10.0);
  }
  for (int i = 0; i < n; ++i) {
    const int b = static_cast<int>(rng.UniformInt(0, blobs - 1));
    for (int k = 0; k < dim; ++k) x(i, k) = centers(b, k) + rng.Normal(0.0, spread);
  }
  return x;
}

void ExpectSameAsPlain(const Eigen::MatrixXd& x, int k, uint64_t seed, int max_iterations) {
  const Eigen::MatrixXd start = KMeansPlusPlus(x, k, seed);
  const LloydResult fast = Lloyd(x, start, max_iterations, 0.0);
  const Plain plain = PlainLloyd(x, start, max_iterations, 0.0);
  EXPECT_EQ(fast.labels, plain.labels);
  EXPECT_EQ(fast.centers, plain.centers);  // bit for bit
  EXPECT_EQ(fast.iterations, plain.iterations);
  EXPECT_EQ(fast.converged, plain.converged);
}

TEST(KMeans, HamerlyLloydEqualsThePlainLoopExactly) {
  ExpectSameAsPlain(Blobs(2000, 16, 12, 1.5, 1), 32, 7, 100);
  ExpectSameAsPlain(Blobs(1500, 3, 5, 2.0, 2), 9, 8, 100);
  ExpectSameAsPlain(Blobs(800, 16, 40, 0.3, 3), 40, 9, 5);  // stopped before convergence
}

TEST(KMeans, ExactTiesAreDecidedLikeThePlainLoop) {
  // Integer grid points: many points sit exactly half-way between two centres.
  Rng rng(4);
  Eigen::MatrixXd x(600, 2);
  for (int i = 0; i < 600; ++i) {
    x(i, 0) = static_cast<double>(rng.UniformInt(0, 6));
    x(i, 1) = static_cast<double>(rng.UniformInt(0, 6));
  }
  for (uint64_t seed : {1u, 2u, 3u, 4u}) ExpectSameAsPlain(x, 6, seed, 100);
}

TEST(KMeans, AnnulusScansEqualThePlainLoopWhenNormsTieOrSpread) {
  // Points on the circle of radius 5 with integer coordinates (and their multiples by 2):
  // centres among them share norms exactly, so a scan's run of centres by norm holds many
  // equal norms, and points tie between centres of one norm.
  const int circle[12][2] = {{5, 0},  {4, 3},   {3, 4},   {0, 5},  {-3, 4}, {-4, 3},
                             {-5, 0}, {-4, -3}, {-3, -4}, {0, -5}, {3, -4}, {4, -3}};
  Rng rng(6);
  Eigen::MatrixXd ring(480, 2);
  for (int i = 0; i < 480; ++i) {
    const int* p = circle[rng.UniformInt(0, 11)];
    const double scale = rng.UniformInt(0, 1) == 0 ? 1.0 : 2.0;
    ring(i, 0) = scale * p[0];
    ring(i, 1) = scale * p[1];
  }
  for (uint64_t seed : {1u, 2u, 3u}) ExpectSameAsPlain(ring, 10, seed, 100);
  // Blobs far apart in norm (the run is a few centres) and one blob around the origin.
  Eigen::MatrixXd spread = Blobs(1200, 8, 16, 0.8, 5);
  for (int i = 0; i < spread.rows(); i += 3) spread.row(i) *= 0.05 * (i % 7);
  ExpectSameAsPlain(spread, 24, 11, 100);
}

TEST(KMeans, DistanceKernelsAgreeBitForBit) {
  const Eigen::MatrixXd x = Blobs(50, 13, 3, 1.0, 5);
  const Eigen::MatrixXd c = Blobs(11, 13, 3, 1.0, 6);
  const double* ct = c.data();  // column-major 11 x 13: (j, dim) at dim * 11 + j
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> xr = x, cr = c;
  std::vector<double> d(11);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    DistancesToCenters(xr.row(i).data(), ct, 11, 13, d.data());
    for (int j = 0; j < 11; ++j) {
      EXPECT_EQ(d[j], SquaredDistance(xr.row(i).data(), cr.row(j).data(), 13));
      EXPECT_NEAR(d[j], (x.row(i) - c.row(j)).squaredNorm(), 1e-12 * d[j]);
    }
  }
}

// The one-pass smallest and second smallest against a sort, on short and long arrays with
// many exact ties (a value repeated at the minimum makes the second equal the first).
TEST(KMeans, ArgMinGivesTheFirstSmallestAndTheSecondSmallest) {
  Rng rng(12);
  for (int trial = 0; trial < 2000; ++trial) {
    const int k = static_cast<int>(rng.UniformInt(1, 70));
    std::vector<double> v(static_cast<size_t>(k));
    // Some trials hold infinities (an overflowed distance), up to all of them.
    const double inf_share = trial % 4 == 0 ? rng.Uniform() : 0.0;
    for (double& x : v) {
      x = static_cast<double>(rng.UniformInt(0, 9)) * 0.25;
      if (rng.Uniform() < inf_share) x = std::numeric_limits<double>::infinity();
    }
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    const int want = static_cast<int>(std::find(v.begin(), v.end(), sorted[0]) - v.begin());
    double second = -1.0;
    EXPECT_EQ(ArgMin(v.data(), k, &second), want);
    EXPECT_EQ(ArgMin(v.data(), k), want);
    EXPECT_EQ(second, k > 1 ? sorted[1] : std::numeric_limits<double>::infinity()) << k;
  }
}

TEST(KMeans, PlusPlusStartsAreDistinctDataPointsAndSeeded) {
  const Eigen::MatrixXd x = Blobs(300, 4, 6, 0.5, 7);
  const Eigen::MatrixXd a = KMeansPlusPlus(x, 10, 3), b = KMeansPlusPlus(x, 10, 3);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, KMeansPlusPlus(x, 10, 4));
  for (Eigen::Index j = 0; j < a.rows(); ++j) {
    bool found = false;
    for (Eigen::Index i = 0; i < x.rows(); ++i) found |= x.row(i) == a.row(j);
    EXPECT_TRUE(found) << j;
    for (Eigen::Index l = 0; l < j; ++l) EXPECT_NE(a.row(l), a.row(j));
  }
}

TEST(KMeans, SameCodebooksForAnyThreadCount) {
  std::vector<Eigen::MatrixXd> sets = {Blobs(3000, 16, 20, 1.0, 8), Blobs(2500, 16, 20, 1.0, 9),
                                       Blobs(2000, 16, 20, 1.0, 10)};
  auto run = [&](int threads) {
    SetDefaultThreads(threads);
    auto r = KMeansBatch(sets, 24, 4, 100, {1, 2, 3});
    SetDefaultThreads(0);
    return r;
  };
  const auto one = run(1), two = run(2), three = run(3);
  for (size_t s = 0; s < sets.size(); ++s) {
    EXPECT_EQ(one[s].centers, two[s].centers);
    EXPECT_EQ(one[s].labels, two[s].labels);
    EXPECT_EQ(one[s].centers, three[s].centers);
    EXPECT_EQ(one[s].distortion, three[s].distortion);
    // A batch equals the single-set calls.
    const KMeansResult single = KMeans(sets[s], 24, 4, 100, s + 1);
    EXPECT_EQ(single.centers, one[s].centers);
  }
}

TEST(KMeans, AttemptsNeverIncreaseTheDistortion) {
  const Eigen::MatrixXd x = Blobs(1200, 8, 15, 1.0, 11);
  double previous = INFINITY;
  for (int attempts : {1, 2, 4, 8}) {
    const double d = KMeans(x, 15, attempts, 100, 5).distortion;
    EXPECT_LE(d, previous * (1 + 1e-12)) << attempts;
    previous = d;
  }
}

}  // namespace
}  // namespace pbdvr::signal
