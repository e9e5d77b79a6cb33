#pragma once
// Average-link hierarchical clustering of demonstrations (thesis section 4.3.1, eq. 4.2).
//
// Every trajectory starts as its own cluster; the closest pair (smallest entry of D) is merged
// and the merged cluster's distances follow eq. 4.2 (size-weighted average, which equals the
// mean of all member-to-member distances). Merging stops when the closest pair is farther than
// threshold_m, or, when num_clusters > 0, when num_clusters clusters remain.
//
// The full merge history (all m - 1 merges, whatever the stopping rule) is returned in SciPy's
// linkage-matrix convention: row k = (left, right, distance, size), 0-based ids, the cluster
// made by row k has id m + k, left < right, rows in merge order (non-decreasing distance for
// average link). Ties are broken by the first pair in row-major order over the current
// clusters' slots (slot = smallest original index of a member), so results do not depend on
// floating-point noise in the order of evaluation; SciPy may break exact ties differently.

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::traj {

struct ClusterOptions {
  double threshold_m = 0.05;  // stop when the two closest clusters are farther than this (m)
  int num_clusters = 0;       // when > 0: cut at this many clusters (threshold_m is ignored)
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct LinkageRow {
  int left = 0;
  int right = 0;
  double distance = 0.0;
  int size = 0;
};

struct ClusterResult {
  // labels[i] is the cluster (1-based) of trajectory i; clusters are numbered in the order of
  // their smallest member index (as in thesis table 4.1).
  std::vector<int> labels;
  int num_clusters = 0;
  std::vector<LinkageRow> linkage;  // m - 1 rows (empty for a single trajectory)
  std::string summary;
};

// D must be square, symmetric, finite and non-negative (checked; throws pbdvr::Error).
ClusterResult AverageLinkCluster(const ClusterOptions& options, const Eigen::MatrixXd& distances);

// Flat clusters from a linkage matrix: cut so that `num_clusters` remain, or (num_clusters == 0)
// keep only merges with distance <= threshold_m. Labels numbered as in ClusterResult.
std::vector<int> CutLinkage(const std::vector<LinkageRow>& linkage, int num_points,
                            double threshold_m, int num_clusters);

// Members (0-based indices) of each cluster 1..max(labels), in increasing index order.
std::vector<std::vector<int>> ClusterMembers(const std::vector<int>& labels);

}  // namespace pbdvr::traj
