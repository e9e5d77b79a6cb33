#include "pbdvr/traj/distance.h"

#include <algorithm>
#include <limits>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::traj {

std::string DistanceOptions::Check() const {
  if (metric != "mean" && metric != "dtw") return "distance metric must be mean or dtw";
  return {};
}

void DistanceOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.AddChoice(section, "metric", &metric, {"mean", "dtw"},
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
  return options.metric == "dtw" ? DtwDistance(a, b) : MeanPointDistance(a, b);
}

Eigen::MatrixXd DistanceMatrix(const DistanceOptions& options, const std::vector<Path3>& paths) {
  if (const std::string problem = options.Check(); !problem.empty()) Fail("{}", problem);
  const Eigen::Index m = static_cast<Eigen::Index>(paths.size());
  if (options.metric == "mean") {
    for (Eigen::Index i = 1; i < m; ++i) {
      if (paths[i].size() != paths[0].size()) {
        Fail(
            "eq. 4.1 needs trajectories of equal length: trajectory {} has {} samples, "
            "trajectory 0 has {} (equalize them or use the dtw metric)",
            i, paths[i].size(), paths[0].size());
      }
    }
  }
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = i + 1; j < m; ++j) {
      d(i, j) = d(j, i) = PathDistance(options, paths[i], paths[j]);
    }
  }
  return d;
}

}  // namespace pbdvr::traj
