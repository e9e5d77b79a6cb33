#include "pbdvr/stats/anova.h"

#include <cmath>

#include <fmt/format.h>
#include <boost/math/distributions/fisher_f.hpp>

#include "pbdvr/core/error.h"

namespace pbdvr::stats {

double FUpperTail(double f, double df1, double df2) {
  if (!(df1 > 0.0 && df2 > 0.0) || !(f >= 0.0) || !std::isfinite(f)) {
    Fail("F tail needs f >= 0 and positive degrees of freedom (got f = {}, df = {}, {})", f, df1,
         df2);
  }
  return boost::math::cdf(boost::math::complement(boost::math::fisher_f(df1, df2), f));
}

double FQuantile(double probability, double df1, double df2) {
  if (!(probability > 0.0 && probability < 1.0) || !(df1 > 0.0 && df2 > 0.0)) {
    Fail("F quantile needs 0 < p < 1 and positive degrees of freedom");
  }
  return boost::math::quantile(boost::math::fisher_f(df1, df2), probability);
}

AnovaResult OneWayAnova(const std::vector<std::vector<double>>& groups) {
  AnovaResult r;
  double grand_sum = 0.0;
  for (const auto& g : groups) {
    if (g.empty()) continue;
    ++r.num_groups;
    for (double v : g) {
      if (!std::isfinite(v)) Fail("ANOVA of a non-finite value ({})", v);
      grand_sum += v;
      ++r.num_samples;
    }
  }
  if (r.num_groups < 2) {
    r.status = AnovaResult::Status::kTooFewGroups;
    r.message = fmt::format("{} non-empty group(s); ANOVA needs 2", r.num_groups);
    return r;
  }
  r.df_between = r.num_groups - 1;
  r.df_within = r.num_samples - r.num_groups;
  if (r.df_within <= 0) {
    r.status = AnovaResult::Status::kTooFewSamples;
    r.message = fmt::format("{} samples in {} groups: no within-group degrees of freedom",
                            r.num_samples, r.num_groups);
    return r;
  }
  const double grand_mean = grand_sum / r.num_samples;
  for (const auto& g : groups) {
    if (g.empty()) continue;
    double sum = 0.0;
    for (double v : g) sum += v;
    const double mean = sum / static_cast<double>(g.size());
    r.ss_between += static_cast<double>(g.size()) * (mean - grand_mean) * (mean - grand_mean);
    for (double v : g) r.ss_within += (v - mean) * (v - mean);
  }
  // Relative to the data's scale: identical samples within every group leave F undefined.
  double scale = 0.0;
  for (const auto& g : groups) {
    for (double v : g) scale = std::max(scale, std::abs(v));
  }
  if (r.ss_within <= 1e-24 * std::max(1.0, scale * scale * r.num_samples)) {
    r.status = AnovaResult::Status::kNoWithinVariance;
    r.message = "no variance within groups: F is undefined";
    return r;
  }
  r.f = (r.ss_between / r.df_between) / (r.ss_within / r.df_within);
  r.p_value = FUpperTail(r.f, r.df_between, r.df_within);
  r.status = AnovaResult::Status::kOk;
  return r;
}

std::string AnovaResult::Summary() const {
  if (!ok()) return "ANOVA not computed: " + message;
  return fmt::format("F({}, {}) = {:.4g}, p = {:.4g}", df_between, df_within, f, p_value);
}

std::string_view ToString(AnovaResult::Status status) {
  switch (status) {
    case AnovaResult::Status::kOk:
      return "ok";
    case AnovaResult::Status::kTooFewGroups:
      return "too_few_groups";
    case AnovaResult::Status::kTooFewSamples:
      return "too_few_samples";
    case AnovaResult::Status::kNoWithinVariance:
      return "no_within_variance";
  }
  return {};
}

}  // namespace pbdvr::stats
