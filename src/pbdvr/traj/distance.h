#pragma once
// Distances between demonstrated trajectories (thesis section 4.3.1).
//
// `mean`: eq. 4.1, the mean point-to-point Euclidean distance between two trajectories of the
// same length N (sample n of one against sample n of the other). The thesis equalizes all
// demonstrations to the shortest length first and names the unequal-length case a limitation.
// `dtw`: dynamic time warping with the Euclidean point cost and steps (1,0), (0,1), (1,1) of
// weight 1; the minimal cumulative cost is divided by (n + m) / 2 so that two equal-length
// trajectories aligned on the diagonal give exactly the eq. 4.1 value (metres). It accepts
// unequal lengths and needs no equalization.

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/core/enum_names.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::traj {

using Path3 = std::vector<Eigen::Vector3d>;

enum class DistanceMetric { kMean, kDtw };  // eq. 4.1 (equal lengths) or DTW (any lengths)
inline constexpr EnumName<DistanceMetric> kDistanceMetricNames[] = {{DistanceMetric::kMean, "mean"},
                                                                    {DistanceMetric::kDtw, "dtw"}};
// The metric's option name ("mean", "dtw"); empty for a value outside the enum.
inline std::string_view ToString(DistanceMetric m) { return NameOf(m, kDistanceMetricNames); }

struct DistanceOptions {
  DistanceMetric metric = DistanceMetric::kMean;
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

// Eq. 4.1. Throws pbdvr::Error when the lengths differ or a path is empty.
double MeanPointDistance(const Path3& a, const Path3& b);
// DTW distance as described above (metres). Throws pbdvr::Error when a path is empty.
double DtwDistance(const Path3& a, const Path3& b);
double PathDistance(const DistanceOptions& options, const Path3& a, const Path3& b);

// The symmetric m x m matrix D of section 4.3.1 (zero diagonal).
Eigen::MatrixXd DistanceMatrix(const DistanceOptions& options, const std::vector<Path3>& paths);

}  // namespace pbdvr::traj
