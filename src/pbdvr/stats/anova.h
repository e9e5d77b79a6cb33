#pragma once
// One-way analysis of variance (fixed effects) with the F distribution's upper-tail p-value.

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace pbdvr::stats {

struct AnovaResult {
  enum class Status { kOk, kTooFewGroups, kTooFewSamples, kNoWithinVariance };
  Status status = Status::kTooFewGroups;
  std::string message;  // why F is not defined, when status != kOk
  int num_groups = 0;   // groups with at least one sample
  int num_samples = 0;
  double ss_between = 0.0, ss_within = 0.0;
  int df_between = 0, df_within = 0;
  double f = 0.0;        // valid when ok()
  double p_value = 0.0;  // P(F(df1, df2) >= f); valid when ok()
  bool ok() const { return status == Status::kOk; }
  std::string Summary() const;
};
// The status as a name in lower snake case (e.g. "no_within_variance"); empty for a value outside
// the enum.
std::string_view ToString(AnovaResult::Status status);

// Groups with no samples are ignored. F needs >= 2 non-empty groups, more samples than groups,
// and a non-zero within-group sum of squares (otherwise F is undefined and status says why).
AnovaResult OneWayAnova(const std::vector<std::vector<double>>& groups);

// Upper tail P(F(df1, df2) >= f) from Boost.Math.
double FUpperTail(double f, double df1, double df2);
// Quantile of the F distribution: FQuantile(0.95, 3, 36) = 2.866.
double FQuantile(double probability, double df1, double df2);

}  // namespace pbdvr::stats
