#include "pbdvr/signal/vq.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/signal/spectral_symbols.h"

namespace pbdvr::signal {
namespace {

// k well-separated blobs in `dim` dimensions, `per` points each; labels[i] = blob of row i.
Eigen::MatrixXd VqBlobs(int k, int per, int dim, uint64_t seed, Eigen::MatrixXd* centers) {
  Rng rng(seed);
  centers->resize(k, dim);
  for (int c = 0; c < k; ++c) {
    for (int d = 0; d < dim; ++d) (*centers)(c, d) = 100.0 * rng.Uniform();
  }
  Eigen::MatrixXd p(k * per, dim);
  for (int i = 0; i < k * per; ++i) {
    for (int d = 0; d < dim; ++d) p(i, d) = (*centers)(i % k, d) + rng.Normal(0.0, 0.1);
  }
  return p;
}

TEST(Vq, CanonicalOrderDoesNotDependOnTheSeed) {
  Eigen::MatrixXd centers;
  const Eigen::MatrixXd p = VqBlobs(6, 25, 16, 5, &centers);
  VqOptions opt;
  opt.codebook_size = 6;
  opt.random_seed = 1;
  const VqResult a = TrainCodebook(opt, p);
  for (uint64_t seed : {2u, 3u, 99u, 12345u}) {
    opt.random_seed = seed;
    const VqResult b = TrainCodebook(opt, p);
    EXPECT_EQ(a.codebook.codewords, b.codebook.codewords) << seed;
    EXPECT_EQ(a.labels, b.labels) << seed;
  }
  // Sorted by norm.
  for (int l = 1; l < 6; ++l) {
    EXPECT_LE(a.codebook.codewords.row(l - 1).norm(), a.codebook.codewords.row(l).norm());
  }
  // Each code word is the mean of its blob (brute force): points of one blob share a label.
  for (int c = 0; c < 6; ++c) {
    Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(16);
    for (int i = c; i < p.rows(); i += 6) mean += p.row(i);
    mean /= 25.0;
    const int label = a.labels[static_cast<size_t>(c)];
    for (int i = c; i < p.rows(); i += 6) EXPECT_EQ(a.labels[static_cast<size_t>(i)], label);
    EXPECT_LT((a.codebook.codewords.row(label) - mean).norm(), 1e-9);
  }
  EXPECT_EQ(a.status, VqStatus::kOk);
}

TEST(Vq, QuantizeIsNearestCodeword) {
  Eigen::MatrixXd centers;
  const Eigen::MatrixXd p = VqBlobs(8, 10, 4, 9, &centers);
  VqOptions opt;
  opt.codebook_size = 5;  // fewer code words than blobs: a genuine k-means problem
  const VqResult r = TrainCodebook(opt, p);
  ASSERT_EQ(r.codebook.size(), 5);
  Rng rng(4);
  double distortion = 0.0;
  for (int i = 0; i < p.rows(); ++i) {
    int best = 0;
    for (int l = 1; l < 5; ++l) {
      if ((r.codebook.codewords.row(l) - p.row(i)).squaredNorm() <
          (r.codebook.codewords.row(best) - p.row(i)).squaredNorm()) {
        best = l;
      }
    }
    EXPECT_EQ(r.labels[static_cast<size_t>(i)], best);
    EXPECT_EQ(r.codebook.Quantize(Eigen::VectorXd(p.row(i).transpose())), best);
    distortion += (r.codebook.codewords.row(best) - p.row(i)).squaredNorm();
  }
  EXPECT_NEAR(r.distortion, distortion, 1e-9 * distortion);
  EXPECT_EQ(r.codebook.QuantizeRows(p), r.labels);
}

TEST(Vq, CappedWhenFewerDistinctFrames) {
  Eigen::MatrixXd p(30, 2);
  for (int i = 0; i < 30; ++i) p.row(i) << i % 3, 2 * (i % 3);
  EXPECT_EQ(CountDistinctRows(p), 3);
  const VqResult r = TrainCodebook(VqOptions{}, p);
  EXPECT_EQ(r.status, VqStatus::kCapped);
  EXPECT_EQ(r.requested_size, 64);
  ASSERT_EQ(r.codebook.size(), 3);
  EXPECT_EQ(r.codebook.codewords.row(0), Eigen::RowVector2d(0, 0));
  EXPECT_EQ(r.codebook.codewords.row(2), Eigen::RowVector2d(2, 4));
  EXPECT_DOUBLE_EQ(r.distortion, 0.0);
  for (int i = 0; i < 30; ++i) EXPECT_EQ(r.labels[static_cast<size_t>(i)], i % 3);
}

TEST(Vq, BadInput) {
  EXPECT_THROW(TrainCodebook(VqOptions{}, Eigen::MatrixXd(0, 4)), Error);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(5, 2);
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TrainCodebook(VqOptions{}, nan), Error);
  VqOptions bad;
  bad.codebook_size = 0;
  EXPECT_FALSE(bad.Check().empty());
}

TEST(SpectralSymbols, ShapesAndRanges) {
  Rng rng(2);
  std::vector<Eigen::MatrixXd> demos;
  for (int d = 0; d < 4; ++d) {
    Eigen::MatrixXd p(159, 3);
    for (int i = 0; i < 159; ++i) {
      for (int c = 0; c < 3; ++c) p(i, c) = std::sin(0.05 * i * (c + 1) + d) + 0.05 * rng.Normal();
    }
    demos.push_back(p);
  }
  VqOptions vq;
  vq.codebook_size = 16;
  const SpectralSymbolsResult r = SpectralSymbols(StftOptions{}, vq, demos);
  ASSERT_EQ(r.symbols.size(), 4u);
  ASSERT_EQ(r.codebooks.size(), 3u);
  EXPECT_EQ(r.num_frames_total, 4 * 14);
  for (int d = 0; d < 4; ++d) {
    EXPECT_EQ(r.symbols[d].rows(), 14);
    EXPECT_EQ(r.symbols[d].cols(), 3);
    EXPECT_EQ(r.spectra[d].cols(), 3 * 16);
    EXPECT_GE(r.symbols[d].minCoeff(), 0);
    EXPECT_LT(r.symbols[d].maxCoeff(), 16);
    for (int a = 0; a < 3; ++a) {
      for (int f = 0; f < 14; ++f) {
        EXPECT_EQ(r.symbols[d](f, a), r.codebooks[a].Quantize(Eigen::VectorXd(
                                          r.spectra[d].block(f, a * 16, 1, 16).transpose())));
      }
    }
  }
  EXPECT_THROW(SpectralSymbols(StftOptions{}, vq, {Eigen::MatrixXd::Zero(10, 3)}), Error);
  EXPECT_THROW(SpectralSymbols(StftOptions{}, vq, {}), Error);
}

}  // namespace
}  // namespace pbdvr::signal
