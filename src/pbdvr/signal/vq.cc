#include "pbdvr/signal/vq.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/core/random.h"
#include "pbdvr/signal/kmeans.h"

namespace pbdvr::signal {
namespace {

bool RowLess(const Eigen::MatrixXd& m, Eigen::Index a, Eigen::Index b) {
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    if (m(a, c) != m(b, c)) return m(a, c) < m(b, c);
  }
  return false;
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

// One representative (the first in sorted order) of each distinct row, in lexicographic order.
std::vector<Eigen::Index> DistinctRowIndices(const Eigen::Ref<const Eigen::MatrixXd>& points) {
  // Row-major, so that comparing two rows reads two contiguous runs.
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m = points;
  const Eigen::Index dim = m.cols();
  auto row = [&](Eigen::Index i) { return m.data() + i * dim; };
  std::vector<Eigen::Index> order(static_cast<size_t>(m.rows()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return std::lexicographical_compare(row(a), row(a) + dim, row(b), row(b) + dim);
  });
  std::vector<Eigen::Index> distinct;
  for (Eigen::Index i : order) {
    if (distinct.empty() || !std::equal(row(i), row(i) + dim, row(distinct.back())))
      distinct.push_back(i);
  }
  return distinct;
}

// Nearest centre of every row of `points` (ties to the lower index) and the sum of the
// squared distances, through the same distance formula as the k-means loop.
std::vector<int> NearestRows(const Eigen::MatrixXd& centers,
                             const Eigen::Ref<const Eigen::MatrixXd>& points, double* distortion) {
  const int k = static_cast<int>(centers.rows()), dim = static_cast<int>(centers.cols());
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = points;
  const double* ct = centers.data();  // column-major k x dim: (j, c) at c * k + j
  std::vector<double> d(static_cast<size_t>(k));
  std::vector<int> labels(static_cast<size_t>(rows.rows()));
  double sum = 0.0;
  for (Eigen::Index i = 0; i < rows.rows(); ++i) {
    DistancesToCenters(rows.row(i).data(), ct, k, dim, d.data());
    const int best = ArgMin(d.data(), k);
    labels[static_cast<size_t>(i)] = best;
    sum += d[static_cast<size_t>(best)];
  }
  if (distortion) *distortion = sum;
  return labels;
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
  return NearestRows(codewords, frame.transpose(), nullptr)[0];
}

std::vector<int> Codebook::QuantizeRows(const Eigen::Ref<const Eigen::MatrixXd>& frames) const {
  if (codewords.rows() == 0) Fail("quantize: empty codebook");
  if (frames.cols() != codewords.cols()) {
    Fail("quantize: frames have {} values, code words have {}", frames.cols(), codewords.cols());
  }
  return NearestRows(codewords, frames, nullptr);
}

int CountDistinctRows(const Eigen::Ref<const Eigen::MatrixXd>& points) {
  return static_cast<int>(DistinctRowIndices(points).size());
}

namespace {

struct Attempt {
  std::vector<int> labels;
  double compactness = 0.0;  // J of eq. 4.4 for the partition and its means
};

// Means of each label's points (rows of empty labels stay 0) and the label counts.
Eigen::MatrixXd LabelMeans(const Eigen::Ref<const Eigen::MatrixXd>& points,
                           const std::vector<int>& labels, int k, std::vector<int>* counts) {
  Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k, points.cols());
  counts->assign(static_cast<size_t>(k), 0);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const int l = labels[static_cast<size_t>(i)];
    sums.row(l) += points.row(i);
    ++(*counts)[static_cast<size_t>(l)];
  }
  for (int l = 0; l < k; ++l) {
    if ((*counts)[static_cast<size_t>(l)] > 0) sums.row(l) /= (*counts)[static_cast<size_t>(l)];
  }
  return sums;
}

// The means of a partition's non-empty groups (k' x dim, in label order).
Eigen::MatrixXd GroupMeans(const Eigen::Ref<const Eigen::MatrixXd>& points,
                           const std::vector<int>& labels, int k) {
  std::vector<int> counts;
  const Eigen::MatrixXd means = LabelMeans(points, labels, k, &counts);
  Eigen::MatrixXd centers(std::count_if(counts.begin(), counts.end(), [](int c) { return c > 0; }),
                          points.cols());
  for (int l = 0, r = 0; l < k; ++l) {
    if (counts[static_cast<size_t>(l)] > 0) centers.row(r++) = means.row(l);
  }
  return centers;
}

// One k-means++ start and Lloyd's loop; judged by J of eq. 4.4 with the partition's means.
Attempt RunAttempt(const Eigen::MatrixXd& points, int k, int max_iterations, double epsilon,
                   uint64_t seed) {
  Attempt a;
  a.labels = Lloyd(points, KMeansPlusPlus(points, k, seed), max_iterations, epsilon).labels;
  std::vector<int> counts;
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> means = LabelMeans(
                                                                                   points, a.labels,
                                                                                   k, &counts),
                                                                               rows = points;
  for (Eigen::Index i = 0; i < rows.rows(); ++i) {
    a.compactness +=
        SquaredDistance(rows.row(i).data(), means.row(a.labels[static_cast<size_t>(i)]).data(),
                        static_cast<int>(rows.cols()));
  }
  return a;
}

}  // namespace

std::vector<KMeansResult> KMeansBatch(const std::vector<Eigen::MatrixXd>& sets, int k, int attempts,
                                      int max_iterations, const std::vector<uint64_t>& seeds,
                                      double epsilon) {
  if (k < 1) Fail("k-means: k must be >= 1 (got {})", k);
  if (attempts < 1) Fail("k-means: attempts must be >= 1 (got {})", attempts);
  if (seeds.size() != sets.size())
    Fail("k-means: {} seeds for {} point sets", seeds.size(), sets.size());
  const size_t m = sets.size();
  std::vector<std::vector<Eigen::Index>> distinct(m);
  double work = 0.0;  // distance terms of one full pass over every attempt
  for (size_t s = 0; s < m; ++s) {
    CheckPoints(sets[s], "k-means");
    distinct[s] = DistinctRowIndices(sets[s]);
    work += static_cast<double>(sets[s].size()) * k * attempts;
  }
  // Every (set, attempt) pair is independent; small problems (HMM mixture starts) stay on
  // the calling thread, where starting threads would cost more than the work.
  const int threads = work < 2e5 ? 1 : 0;
  std::vector<Attempt> runs(m * static_cast<size_t>(attempts));
  ParallelFor(
      runs.size(),
      [&](size_t r) {
        const size_t s = r / static_cast<size_t>(attempts);
        if (static_cast<int>(distinct[s].size()) <= k) return;
        const uint64_t stream = Rng::DeriveU64(seeds[s], 0x6b6d65616e73);
        runs[r] = RunAttempt(sets[s], k, max_iterations, epsilon,
                             Rng::DeriveU64(stream, r % static_cast<size_t>(attempts)));
      },
      threads);
  std::vector<KMeansResult> results(m);
  ParallelFor(
      m,
      [&](size_t s) {
        const Eigen::MatrixXd& points = sets[s];
        Eigen::MatrixXd centers;
        if (static_cast<int>(distinct[s].size()) <= k) {
          // No more groups than distinct points: the exact optimum is the points themselves.
          centers.resize(static_cast<Eigen::Index>(distinct[s].size()), points.cols());
          for (size_t i = 0; i < distinct[s].size(); ++i) {
            centers.row(static_cast<Eigen::Index>(i)) = points.row(distinct[s][i]);
          }
        } else {
          // The most compact attempt (the first on ties); its centres recomputed from the
          // partition, so that the same partition gives the same bits whatever the start.
          size_t best = s * static_cast<size_t>(attempts);
          for (size_t r = best + 1; r < (s + 1) * static_cast<size_t>(attempts); ++r) {
            if (runs[r].compactness < runs[best].compactness) best = r;
          }
          centers = GroupMeans(points, runs[best].labels, k);
        }
        results[s].centers = CanonicalOrder(centers);
        results[s].labels = NearestRows(results[s].centers, points, &results[s].distortion);
      },
      threads);
  return results;
}

KMeansResult KMeans(const Eigen::Ref<const Eigen::MatrixXd>& points, int k, int attempts,
                    int max_iterations, uint64_t seed, double epsilon) {
  return std::move(
      KMeansBatch({Eigen::MatrixXd(points)}, k, attempts, max_iterations, {seed}, epsilon)[0]);
}

std::vector<VqResult> TrainCodebooks(const VqOptions& options,
                                     const std::vector<Eigen::MatrixXd>& frame_sets,
                                     const std::vector<uint64_t>& seeds) {
  if (std::string why = options.Check(); !why.empty()) Fail("vector quantization: {}", why);
  for (const auto& frames : frame_sets) CheckPoints(frames, "vector quantization");
  std::vector<KMeansResult> km = KMeansBatch(frame_sets, options.codebook_size, options.attempts,
                                             options.max_iterations, seeds, options.epsilon);
  std::vector<VqResult> out(frame_sets.size());
  for (size_t s = 0; s < frame_sets.size(); ++s) {
    VqResult& result = out[s];
    result.requested_size = options.codebook_size;
    result.codebook.codewords = std::move(km[s].centers);
    result.labels = std::move(km[s].labels);
    result.distortion = km[s].distortion;
    // Fewer distinct frames than requested code words: k-means gave them back exactly.
    if (result.codebook.size() < options.codebook_size &&
        CountDistinctRows(frame_sets[s]) < options.codebook_size) {
      const int distinct = result.codebook.size();
      result.status = VqStatus::kCapped;
      result.message =
          fmt::format("codebook capped from {} to {} code words: only {} distinct frames",
                      options.codebook_size, distinct, distinct);
      Warn(result.message);
    }
    result.summary = fmt::format(
        "codebook of {} code words (dim {}) from {} frames, distortion {:.6g}",
        result.codebook.size(), result.codebook.dim(), frame_sets[s].rows(), result.distortion);
  }
  return out;
}

VqResult TrainCodebook(const VqOptions& options, const Eigen::Ref<const Eigen::MatrixXd>& frames) {
  return std::move(TrainCodebooks(options, {Eigen::MatrixXd(frames)}, {options.random_seed})[0]);
}

std::string_view ToString(VqStatus status) {
  switch (status) {
    case VqStatus::kOk:
      return "ok";
    case VqStatus::kCapped:
      return "capped";
  }
  return {};
}

}  // namespace pbdvr::signal
