#include "pbdvr/traj/cluster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/memory.h"
#include "pbdvr/core/options.h"
#include "pbdvr/core/parallel.h"

namespace pbdvr::traj {

std::string ClusterOptions::Check() const {
  if (!std::isfinite(threshold_m) || threshold_m < 0.0) {
    return "cluster threshold must be a finite distance >= 0 m";
  }
  if (num_clusters < 0) return "number of clusters must be >= 1 (or 0 to use the threshold)";
  return {};
}

void ClusterOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.Add(section, "threshold", &threshold_m,
               "stop merging when the closest clusters are farther than this (m)");
  registry.Add(section, "num_clusters", &num_clusters,
               "cut at this many clusters instead of the threshold (0 = use the threshold)");
  const std::string s(section);
  registry.Alias(s + ".threshold", "threshold");
  registry.Alias(s + ".num_clusters", "num-clusters");
}

namespace {

// The entry-by-entry scan, in row-major order, names the first bad entry; it runs only when
// the vectorised test below has found one (a 1,500 x 1,500 matrix is read once, by columns).
void FailAtFirstBadEntry(const Eigen::MatrixXd& d) {
  for (Eigen::Index i = 0; i < d.rows(); ++i) {
    for (Eigen::Index j = 0; j < d.cols(); ++j) {
      if (!std::isfinite(d(i, j)) || d(i, j) < 0.0) {
        Fail("distance matrix entry ({}, {}) is not a finite distance >= 0", i, j);
      }
      if (d(i, j) != d(j, i)) Fail("distance matrix is not symmetric at ({}, {})", i, j);
    }
  }
}

void CheckDistances(const Eigen::MatrixXd& d) {
  if (d.rows() != d.cols()) Fail("distance matrix is {} x {}, not square", d.rows(), d.cols());
  // NaN fails both >= 0 and the finiteness test; symmetry compared tile by tile so that the
  // transposed reads stay in cache. One column strip of tiles per item, on every core.
  constexpr Eigen::Index kTile = 64;
  const size_t strips = static_cast<size_t>((d.cols() + kTile - 1) / kTile);
  std::vector<char> ok(strips, 1);
  ParallelFor(strips, [&](size_t s) {
    const Eigen::Index j0 = static_cast<Eigen::Index>(s) * kTile;
    const Eigen::Index cols = std::min(kTile, d.cols() - j0);
    const auto strip = d.middleCols(j0, cols).array();
    bool good = strip.allFinite() && (strip >= 0.0).all();
    for (Eigen::Index i0 = j0; good && i0 < d.rows(); i0 += kTile) {
      const Eigen::Index rows = std::min(kTile, d.rows() - i0);
      good =
          (d.block(i0, j0, rows, cols).array() == d.block(j0, i0, cols, rows).transpose().array())
              .all();
    }
    ok[s] = good;
  });
  if (std::count(ok.begin(), ok.end(), 0) > 0) FailAtFirstBadEntry(d);
}

int Find(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// All m - 1 merges of average link (eq. 4.2). Every read goes down a column of the working
// copy (kept symmetric), which is contiguous in Eigen's column-major storage.
std::vector<LinkageRow> AverageLinkMerges(const Eigen::MatrixXd& distances) {
  const int m = static_cast<int>(distances.rows());
  Eigen::MatrixXd work(m, m);
  AdviseHugePages(work.data(), static_cast<size_t>(work.size()) * sizeof(double));
  constexpr int kCopyCols = 64;  // the copy on every core, a strip of columns per item
  ParallelFor(static_cast<size_t>((m + kCopyCols - 1) / kCopyCols), [&](size_t s) {
    const int j0 = static_cast<int>(s) * kCopyCols, cols = std::min(kCopyCols, m - j0);
    work.middleCols(j0, cols) = distances.middleCols(j0, cols);
  });
  double* const d = work.data();
  auto at = [&](int row, int col) -> double& { return d[row + static_cast<ptrdiff_t>(col) * m]; };
  std::vector<LinkageRow> linkage;
  linkage.reserve(static_cast<size_t>(std::max(0, m - 1)));
  std::vector<int> size(m, 1), id(m);
  std::iota(id.begin(), id.end(), 0);
  std::vector<char> active(m, 1);
  const double inf = std::numeric_limits<double>::infinity();
  // Nearest active neighbour of each slot among the later slots (first one on ties): the
  // global closest pair is then the first row with the smallest cached distance.
  std::vector<int> nn(m, -1);
  std::vector<double> nn_d(m, inf);
  auto refresh = [&](int i) {
    int best = -1;
    double best_d = inf;
    const double* col = d + static_cast<ptrdiff_t>(i) * m;  // (j, i) = (i, j)
    for (int j = i + 1; j < m; ++j) {
      if (active[j] && col[j] < best_d) {
        best_d = col[j];
        best = j;
      }
    }
    nn[i] = best;
    nn_d[i] = best_d;
  };
  for (int i = 0; i < m; ++i) refresh(i);
  for (int step = 0; step + 1 < m; ++step) {
    int i = -1;
    for (int s = 0; s < m; ++s) {
      if (active[s] && nn[s] >= 0 && (i < 0 || nn_d[s] < nn_d[i])) i = s;
    }
    const int j = nn[i];  // i < j: the merged cluster keeps slot i (its smallest member)
    const double dij = at(i, j);
    linkage.push_back({std::min(id[i], id[j]), std::max(id[i], id[j]), dij, size[i] + size[j]});
    // Eq. 4.2 (Lance-Williams update for average link).
    double* col_i = d + static_cast<ptrdiff_t>(i) * m;
    const double* col_j = d + static_cast<ptrdiff_t>(j) * m;
    for (int s = 0; s < m; ++s) {
      if (!active[s] || s == i || s == j) continue;
      col_i[s] = (size[i] * col_i[s] + size[j] * col_j[s]) / (size[i] + size[j]);
      at(i, s) = col_i[s];
    }
    size[i] += size[j];
    id[i] = m + step;
    active[j] = 0;
    refresh(i);
    for (int s = 0; s < i; ++s) {
      if (!active[s]) continue;
      if (nn[s] == i || nn[s] == j) {
        refresh(s);
      } else if (col_i[s] < nn_d[s] || (col_i[s] == nn_d[s] && i < nn[s])) {
        nn_d[s] = col_i[s];
        nn[s] = i;
      }
    }
    for (int s = i + 1; s < m; ++s) {
      if (active[s] && nn[s] == j) refresh(s);
    }
  }
  return linkage;
}

}  // namespace

std::vector<std::vector<int>> ClusterMembers(const std::vector<int>& labels) {
  int k = 0;
  for (int l : labels) k = std::max(k, l);
  std::vector<std::vector<int>> members(k);
  for (size_t i = 0; i < labels.size(); ++i) members[labels[i] - 1].push_back(static_cast<int>(i));
  return members;
}

std::vector<int> CutLinkage(const std::vector<LinkageRow>& linkage, int num_points,
                            double threshold_m, int num_clusters) {
  // Union-find over original points; linkage ids >= num_points are mapped to a representative.
  std::vector<int> parent(num_points);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> representative(linkage.size());
  auto point_of = [&](int id) { return id < num_points ? id : representative[id - num_points]; };
  const size_t merges = num_clusters > 0
                            ? static_cast<size_t>(std::max(0, num_points - num_clusters))
                            : linkage.size();
  for (size_t k = 0; k < linkage.size(); ++k) {
    const int a = Find(parent, point_of(linkage[k].left));
    const int b = Find(parent, point_of(linkage[k].right));
    representative[k] = std::min(a, b);
    if (k >= merges) break;
    // The thesis stops at the first pair farther than the threshold (greedy prefix).
    if (num_clusters == 0 && linkage[k].distance > threshold_m) break;
    parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<int> labels(num_points, 0);
  std::vector<int> root_label(num_points, 0);
  int next = 0;
  for (int i = 0; i < num_points; ++i) {
    const int r = Find(parent, i);
    if (root_label[r] == 0) root_label[r] = ++next;
    labels[i] = root_label[r];
  }
  return labels;
}

ClusterResult AverageLinkCluster(const ClusterOptions& options, const Eigen::MatrixXd& distances) {
  if (const std::string problem = options.Check(); !problem.empty()) Fail("{}", problem);
  CheckDistances(distances);
  const int m = static_cast<int>(distances.rows());
  if (m == 0) Fail("no trajectories to cluster");
  if (options.num_clusters > m) {
    Fail("cannot cut {} trajectories into {} clusters", m, options.num_clusters);
  }
  ClusterResult result;
  result.linkage = AverageLinkMerges(distances);
  result.labels = CutLinkage(result.linkage, m, options.threshold_m, options.num_clusters);
  result.num_clusters = *std::max_element(result.labels.begin(), result.labels.end());
  std::string sizes;
  for (const auto& members : ClusterMembers(result.labels)) {
    sizes += (sizes.empty() ? "" : ", ") + std::to_string(members.size());
  }
  result.summary = fmt::format(
      "{} trajectories in {} clusters (sizes {}) by average link{}", m, result.num_clusters, sizes,
      options.num_clusters > 0 ? fmt::format(", cut at {} clusters", options.num_clusters)
                               : fmt::format(", threshold {} m", options.threshold_m));
  return result;
}

}  // namespace pbdvr::traj
