#include "pbdvr/signal/distance_filter.h"

#include <cmath>

#include "pbdvr/core/error.h"

namespace pbdvr::signal {

std::string DistanceFilterOptions::Check() const {
  if (!std::isfinite(min_distance_m) || min_distance_m < 0.0) {
    return "min_distance_m must be a finite number >= 0";
  }
  return {};
}

void DistanceFilterOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.Add(section, "min_distance_m", &min_distance_m,
               "drop samples closer than this to the last accepted one (m; 0 keeps all)");
}

std::vector<int> DistanceFilterIndices(const DistanceFilterOptions& options,
                                       const Eigen::Ref<const Eigen::MatrixXd>& points) {
  if (std::string why = options.Check(); !why.empty()) Fail("distance filter: {}", why);
  const int n = static_cast<int>(points.rows());
  for (int i = 0; i < n; ++i) {
    if (!points.row(i).allFinite()) Fail("distance filter: sample {} is not finite", i);
  }
  std::vector<int> kept;
  if (n == 0) return kept;
  kept.push_back(0);
  // Squared distances avoid a square root per sample; the threshold is squared once.
  const double min_sq = options.min_distance_m * options.min_distance_m;
  for (int i = 1; i + 1 < n; ++i) {
    if ((points.row(i) - points.row(kept.back())).squaredNorm() >= min_sq) kept.push_back(i);
  }
  if (n > 1) kept.push_back(n - 1);
  return kept;
}

Eigen::MatrixXd DistanceFilter(const DistanceFilterOptions& options,
                               const Eigen::Ref<const Eigen::MatrixXd>& points) {
  const std::vector<int> kept = DistanceFilterIndices(options, points);
  Eigen::MatrixXd out(static_cast<Eigen::Index>(kept.size()), points.cols());
  for (size_t i = 0; i < kept.size(); ++i)
    out.row(static_cast<Eigen::Index>(i)) = points.row(kept[i]);
  return out;
}

}  // namespace pbdvr::signal
