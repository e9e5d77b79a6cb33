#include "pbdvr/signal/vq.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <opencv2/core.hpp>

#include "pbdvr/core/error.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/core/random.h"

namespace pbdvr::signal {
namespace {

bool RowLess(const Eigen::MatrixXd& m, Eigen::Index a, Eigen::Index b) {
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    if (m(a, c) != m(b, c)) return m(a, c) < m(b, c);
  }
  return false;
}

bool RowEqual(const Eigen::Ref<const Eigen::MatrixXd>& m, Eigen::Index a, Eigen::Index b) {
  return (m.row(a).array() == m.row(b).array()).all();
}

// Rows sorted by increasing norm, ties by lexicographic order: the canonical code-word order.
Eigen::MatrixXd CanonicalOrder(const Eigen::MatrixXd& centers) {
  std::vector<Eigen::Index> order(static_cast<size_t>(centers.rows()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  const Eigen::VectorXd norms = centers.rowwise().squaredNorm();
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    if (norms(a) != norms(b)) return norms(a) < norms(b);
    return RowLess(centers, a, b);
  });
  Eigen::MatrixXd out(centers.rows(), centers.cols());
  for (size_t i = 0; i < order.size(); ++i)
    out.row(static_cast<Eigen::Index>(i)) = centers.row(order[i]);
  return out;
}

std::vector<Eigen::Index> DistinctRowIndices(const Eigen::Ref<const Eigen::MatrixXd>& points) {
  const Eigen::MatrixXd m = points;
  std::vector<Eigen::Index> order(static_cast<size_t>(m.rows()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index a, Eigen::Index b) { return RowLess(m, a, b); });
  std::vector<Eigen::Index> distinct;
  for (Eigen::Index i : order) {
    if (distinct.empty() || !RowEqual(points, distinct.back(), i)) distinct.push_back(i);
  }
  return distinct;
}

int Nearest(const Eigen::MatrixXd& centers, const Eigen::Ref<const Eigen::RowVectorXd>& x,
            double* sq_distance) {
  int best = 0;
  double best_d = (centers.row(0) - x).squaredNorm();
  for (Eigen::Index l = 1; l < centers.rows(); ++l) {
    const double d = (centers.row(l) - x).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(l);
    }
  }
  if (sq_distance) *sq_distance = best_d;
  return best;
}

void CheckPoints(const Eigen::Ref<const Eigen::MatrixXd>& points, const char* what) {
  if (points.rows() == 0 || points.cols() == 0) Fail("{}: no data to quantize", what);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (!points.row(i).allFinite()) Fail("{}: frame {} holds a non-finite value", what, i);
  }
}

}  // namespace

std::string VqOptions::Check() const {
  if (codebook_size < 1) return "codebook_size must be >= 1";
  if (attempts < 1) return "attempts must be >= 1";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (!std::isfinite(epsilon) || epsilon < 0.0) return "epsilon must be >= 0";
  return {};
}

void VqOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.Add(section, "codebook_size", &codebook_size,
               "code words L per axis (thesis: 64; capped at the distinct frames)");
  registry.Add(section, "attempts", &attempts, "k-means restarts (k-means++ starts)");
  registry.Add(section, "max_iterations", &max_iterations, "k-means iterations per attempt");
  registry.Add(section, "epsilon", &epsilon, "k-means stops when centres move less than this");
  registry.Add(section, "random_seed", &random_seed, "seed of the k-means++ starts");
}

int Codebook::Quantize(const Eigen::Ref<const Eigen::VectorXd>& frame) const {
  if (codewords.rows() == 0) Fail("quantize: empty codebook");
  if (frame.size() != codewords.cols()) {
    Fail("quantize: frame has {} values, code words have {}", frame.size(), codewords.cols());
  }
  return Nearest(codewords, frame.transpose(), nullptr);
}

std::vector<int> Codebook::QuantizeRows(const Eigen::Ref<const Eigen::MatrixXd>& frames) const {
  std::vector<int> out(static_cast<size_t>(frames.rows()));
  for (Eigen::Index i = 0; i < frames.rows(); ++i) {
    out[static_cast<size_t>(i)] = Quantize(Eigen::VectorXd(frames.row(i).transpose()));
  }
  return out;
}

int CountDistinctRows(const Eigen::Ref<const Eigen::MatrixXd>& points) {
  return static_cast<int>(DistinctRowIndices(points).size());
}

KMeansResult KMeans(const Eigen::Ref<const Eigen::MatrixXd>& points, int k, int attempts,
                    int max_iterations, uint64_t seed, double epsilon) {
  CheckPoints(points, "k-means");
  if (k < 1) Fail("k-means: k must be >= 1 (got {})", k);
  const Eigen::Index n = points.rows(), dim = points.cols();
  const std::vector<Eigen::Index> distinct = DistinctRowIndices(points);
  Eigen::MatrixXd centers;
  if (static_cast<int>(distinct.size()) <= k) {
    // No more groups than distinct points: the exact optimum is the points themselves.
    centers.resize(static_cast<Eigen::Index>(distinct.size()), dim);
    for (size_t i = 0; i < distinct.size(); ++i) {
      centers.row(static_cast<Eigen::Index>(i)) = points.row(distinct[i]);
    }
  } else {
    cv::Mat data(static_cast<int>(n), static_cast<int>(dim), CV_32F);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index c = 0; c < dim; ++c) {
        data.at<float>(static_cast<int>(i), static_cast<int>(c)) = static_cast<float>(points(i, c));
      }
    }
    // cv::RNG's multiply-with-carry state must be non-zero.
    cv::theRNG().state = Rng::Derive(seed, 0x6b6d65616e73).NextU64() | 1u;
    cv::Mat labels, cv_centers;
    cv::kmeans(
        data, k, labels,
        cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, max_iterations, epsilon),
        attempts, cv::KMEANS_PP_CENTERS, cv_centers);
    // Centres recomputed in double from OpenCV's partition: the same partition then gives
    // bit-identical centres whatever the start, which the canonical order relies on.
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k, dim);
    std::vector<int> counts(static_cast<size_t>(k), 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      const int l = labels.at<int>(static_cast<int>(i));
      sums.row(l) += points.row(i);
      ++counts[static_cast<size_t>(l)];
    }
    int used = 0;
    for (int l = 0; l < k; ++l) used += counts[static_cast<size_t>(l)] > 0;
    centers.resize(used, dim);
    for (int l = 0, r = 0; l < k; ++l) {
      if (counts[static_cast<size_t>(l)] > 0)
        centers.row(r++) = sums.row(l) / counts[static_cast<size_t>(l)];
    }
  }
  KMeansResult result;
  result.centers = CanonicalOrder(centers);
  result.labels.resize(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    double d = 0.0;
    result.labels[static_cast<size_t>(i)] = Nearest(result.centers, points.row(i), &d);
    result.distortion += d;
  }
  return result;
}

VqResult TrainCodebook(const VqOptions& options, const Eigen::Ref<const Eigen::MatrixXd>& frames) {
  if (std::string why = options.Check(); !why.empty()) Fail("vector quantization: {}", why);
  CheckPoints(frames, "vector quantization");
  VqResult result;
  result.requested_size = options.codebook_size;
  const int distinct = CountDistinctRows(frames);
  if (distinct < options.codebook_size) {
    result.status = VqStatus::kCapped;
    result.message =
        fmt::format("codebook capped from {} to {} code words: only {} distinct frames",
                    options.codebook_size, distinct, distinct);
    Warn(result.message);
  }
  KMeansResult km = KMeans(frames, options.codebook_size, options.attempts, options.max_iterations,
                           options.random_seed, options.epsilon);
  result.codebook.codewords = std::move(km.centers);
  result.labels = std::move(km.labels);
  result.distortion = km.distortion;
  result.summary =
      fmt::format("codebook of {} code words (dim {}) from {} frames, distortion {:.6g}",
                  result.codebook.size(), result.codebook.dim(), frames.rows(), result.distortion);
  return result;
}

}  // namespace pbdvr::signal
