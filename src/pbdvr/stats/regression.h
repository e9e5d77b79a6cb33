#pragma once
// Ordinary least squares for a straight line y = a + b x, with r^2 and t-based confidence
// intervals of both coefficients.

#include <span>
#include <string>
#include <string_view>

namespace pbdvr::stats {

struct LineFit {
  enum class Status { kOk, kTooFewPoints, kConstantX };
  Status status = Status::kTooFewPoints;
  std::string message;
  size_t n = 0;
  double slope = 0.0;        // b
  double intercept = 0.0;    // a
  double r2 = 0.0;           // coefficient of determination (1 when y is constant and fit exact)
  double residual_sd = 0.0;  // sqrt(SSE / (n - 2)); valid when n >= 3
  double slope_half_width = 0.0;  // of the confidence interval; valid when has_intervals()
  double intercept_half_width = 0.0;
  bool ok() const { return status == Status::kOk; }
  bool has_intervals() const { return ok() && n >= 3; }
  std::string Summary() const;
};
// The status as a name in lower snake case (e.g. "constant_x"); empty for a value outside the enum.
std::string_view ToString(LineFit::Status status);

// Throws pbdvr::Error when x and y differ in length or hold a non-finite value.
LineFit FitLine(std::span<const double> x, std::span<const double> y, double level = 0.95);

}  // namespace pbdvr::stats
