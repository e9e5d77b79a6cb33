#pragma once
// Descriptive statistics and t-based confidence intervals. Functions that need more samples
// than they get return a Summary with `valid == false` rather than a NaN, so callers can print an
// explicit empty cell.

#include <cstddef>
#include <span>

namespace pbdvr::stats {

struct Summary {
  size_t n = 0;
  double mean = 0.0;  // meaningful when n >= 1
  double sd = 0.0;    // sample SD (n - 1 denominator); meaningful when has_sd()
  bool has_mean() const { return n >= 1; }
  bool has_sd() const { return n >= 2; }
};

// Mean and sample standard deviation (two-pass, so large offsets do not lose precision).
// Throws pbdvr::Error on a NaN or infinite value.
Summary Summarize(std::span<const double> values);

struct ConfidenceInterval {
  bool valid = false;  // false when fewer than two samples
  double mean = 0.0;
  double half_width = 0.0;
  double lower() const { return mean - half_width; }
  double upper() const { return mean + half_width; }
};

// Two-sided interval for the mean from Student's t with n - 1 degrees of freedom.
ConfidenceInterval MeanConfidenceInterval(std::span<const double> values, double level = 0.95);

// Quantile of Student's t (Boost.Math), e.g. StudentTQuantile(0.975, 9) = 2.262.
double StudentTQuantile(double probability, double degrees_of_freedom);

}  // namespace pbdvr::stats
