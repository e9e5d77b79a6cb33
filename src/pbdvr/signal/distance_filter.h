#pragma once
// Distance filtering (thesis section 4.3): a tracker sampled every 20 ms records many nearly
// identical samples while the hand is slow; dropping samples closer than a threshold to the
// last accepted one reduces memory and later processing without changing the path's shape.

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/core/options.h"

namespace pbdvr::signal {

struct DistanceFilterOptions {
  // A sample is dropped when closer than this to the last accepted sample (0 keeps all).
  double min_distance_m = 0.0;

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

// Indices (increasing) of the samples kept from `points` (one row per sample, any number of
// columns, usually x,y,z in metres). The first and the last sample are always kept, even when
// the last one is closer than the threshold to the previous accepted sample. Throws
// pbdvr::Error on non-finite values. An empty input gives an empty result.
std::vector<int> DistanceFilterIndices(const DistanceFilterOptions& options,
                                       const Eigen::Ref<const Eigen::MatrixXd>& points);

// The kept rows of `points`, in their original order.
Eigen::MatrixXd DistanceFilter(const DistanceFilterOptions& options,
                               const Eigen::Ref<const Eigen::MatrixXd>& points);

}  // namespace pbdvr::signal
