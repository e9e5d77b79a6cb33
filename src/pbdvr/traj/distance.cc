#include "pbdvr/traj/distance.h"

#include <algorithm>
#include <limits>

#include "pbdvr/core/error.h"
#include "pbdvr/core/memory.h"
#include "pbdvr/core/options.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/traj/distance_kernels.h"

namespace pbdvr::traj {

std::string DistanceOptions::Check() const {
  if (ToString(metric).empty()) return "distance metric must be mean or dtw";
  return {};
}

void DistanceOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.AddEnum(section, "metric", &metric, kDistanceMetricNames,
                   "trajectory distance: mean point-to-point (eq. 4.1, equal lengths) or DTW");
}

double MeanPointDistance(const Path3& a, const Path3& b) {
  if (a.empty() || b.empty()) Fail("mean point distance of an empty trajectory");
  if (a.size() != b.size()) {
    Fail(
        "eq. 4.1 needs trajectories of equal length ({} and {} samples): equalize them or use "
        "the dtw metric",
        a.size(), b.size());
  }
  double sum = 0.0;
  for (size_t n = 0; n < a.size(); ++n) sum += (a[n] - b[n]).norm();
  return sum / static_cast<double>(a.size());
}

double DtwDistance(const Path3& a, const Path3& b) {
  if (a.empty() || b.empty()) Fail("DTW distance of an empty trajectory");
  const size_t n = a.size(), m = b.size();
  const double inf = std::numeric_limits<double>::infinity();
  // Two rows of the cumulative-cost table are enough: row i depends only on row i - 1.
  std::vector<double> prev(m + 1, inf), cur(m + 1, inf);
  prev[0] = 0.0;
  for (size_t i = 1; i <= n; ++i) {
    cur[0] = inf;
    for (size_t j = 1; j <= m; ++j) {
      const double cost = (a[i - 1] - b[j - 1]).norm();
      cur[j] = cost + std::min({prev[j - 1], prev[j], cur[j - 1]});
    }
    std::swap(prev, cur);
  }
  return prev[m] / (0.5 * static_cast<double>(n + m));
}

double PathDistance(const DistanceOptions& options, const Path3& a, const Path3& b) {
  return options.metric == DistanceMetric::kDtw ? DtwDistance(a, b) : MeanPointDistance(a, b);
}

namespace {

void CheckEqualLengths(const std::vector<Path3>& paths) {
  for (size_t i = 0; i < paths.size(); ++i) {
    if (paths[i].empty()) Fail("mean point distance: trajectory {} is empty", i);
    if (paths[i].size() != paths[0].size()) {
      Fail(
          "eq. 4.1 needs trajectories of equal length: trajectory {} has {} samples, "
          "trajectory 0 has {} (equalize them or use the dtw metric)",
          i, paths[i].size(), paths[0].size());
    }
  }
}

// Eq. 4.1 for every pair: kRowTile rows at a time against all later trajectories, the tiles
// spread over the cores; each tile writes only its own entries (j > i of column i), so the
// matrix does not depend on the thread count. The upper triangle is then mirrored block by
// block (row-wise writes one at a time would miss the cache on every entry).
Eigen::MatrixXd MeanDistanceMatrix(const std::vector<Path3>& paths) {
  CheckEqualLengths(paths);
  const Eigen::Index m = static_cast<Eigen::Index>(paths.size());
  Eigen::MatrixXd d(m, m);  // every entry is written below
  AdviseHugePages(d.data(), static_cast<size_t>(d.size()) * sizeof(double));
  d.diagonal().setZero();
  if (m < 2) return d;
  const PackedPaths packed = PackPaths(paths);
  const MeanRowKernel kernel = BestMeanRowKernel();
  const size_t tiles = (static_cast<size_t>(m) - 1 + kRowTile - 1) / kRowTile;
  ParallelFor(tiles, [&](size_t tile) {
    const Eigen::Index first = static_cast<Eigen::Index>(tile * kRowTile);
    double* out[kRowTile] = {};
    for (Eigen::Index r = 0; r < static_cast<Eigen::Index>(kRowTile) && first + r < m; ++r) {
      out[r] = d.col(first + r).data();
    }
    kernel(packed, static_cast<size_t>(first), out);
  });
  constexpr Eigen::Index kBlock = 64;
  const size_t blocks = static_cast<size_t>((m + kBlock - 1) / kBlock);
  ParallelFor(blocks, [&](size_t b) {
    // Column block b of the upper triangle from row block b of the lower one.
    const Eigen::Index j0 = static_cast<Eigen::Index>(b) * kBlock;
    const Eigen::Index cols = std::min(kBlock, m - j0);
    for (Eigen::Index i0 = 0; i0 <= j0; i0 += kBlock) {
      const Eigen::Index rows = std::min(kBlock, m - i0);
      for (Eigen::Index j = j0; j < j0 + cols; ++j) {
        for (Eigen::Index i = i0; i < std::min(i0 + rows, j); ++i) d(i, j) = d(j, i);
      }
    }
  });
  return d;
}

Eigen::MatrixXd DtwDistanceMatrix(const std::vector<Path3>& paths) {
  const Eigen::Index m = static_cast<Eigen::Index>(paths.size());
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m, m);
  for (size_t i = 0; i < paths.size(); ++i) {
    if (paths[i].empty()) Fail("DTW distance: trajectory {} is empty", i);
  }
  // One task per pair (not per row): DTW rows are long and few, so pairs balance better.
  const size_t pairs = static_cast<size_t>(m) * static_cast<size_t>(m - 1) / 2;
  std::vector<double> values(pairs);
  std::vector<std::pair<int, int>> index;
  index.reserve(pairs);
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) index.emplace_back(i, j);
  }
  ParallelFor(pairs, [&](size_t k) {
    values[k] = DtwDistance(paths[index[k].first], paths[index[k].second]);
  });
  for (size_t k = 0; k < pairs; ++k) {
    d(index[k].first, index[k].second) = d(index[k].second, index[k].first) = values[k];
  }
  return d;
}

}  // namespace

Eigen::MatrixXd DistanceMatrix(const DistanceOptions& options, const std::vector<Path3>& paths) {
  if (const std::string problem = options.Check(); !problem.empty()) Fail("{}", problem);
  return options.metric == DistanceMetric::kMean ? MeanDistanceMatrix(paths)
                                                 : DtwDistanceMatrix(paths);
}

}  // namespace pbdvr::traj
