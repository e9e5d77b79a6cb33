#include "pbdvr/stats/regression.h"

#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/stats/descriptive.h"

namespace pbdvr::stats {

LineFit FitLine(std::span<const double> x, std::span<const double> y, double level) {
  if (x.size() != y.size()) Fail("line fit: {} x values but {} y values", x.size(), y.size());
  LineFit fit;
  fit.n = x.size();
  for (size_t i = 0; i < fit.n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) Fail("line fit: non-finite point {}", i);
  }
  if (fit.n < 2) {
    fit.status = LineFit::Status::kTooFewPoints;
    fit.message = fmt::format("{} point(s); a line needs 2", fit.n);
    return fit;
  }
  const double mx = Summarize(x).mean, my = Summarize(y).mean;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (size_t i = 0; i < fit.n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 1e-24 * std::max(1.0, mx * mx)) {
    fit.status = LineFit::Status::kConstantX;
    fit.message = "all x values are equal: the slope is undefined";
    return fit;
  }
  fit.slope = sxy / sxx;
  fit.intercept = my - fit.slope * mx;
  double sse = 0.0;
  for (size_t i = 0; i < fit.n; ++i) {
    const double e = y[i] - (fit.intercept + fit.slope * x[i]);
    sse += e * e;
  }
  fit.r2 = syy > 0.0 ? std::max(0.0, 1.0 - sse / syy) : 1.0;
  fit.status = LineFit::Status::kOk;
  if (fit.n >= 3) {
    const double dof = static_cast<double>(fit.n - 2);
    fit.residual_sd = std::sqrt(sse / dof);
    const double t = StudentTQuantile(0.5 + level / 2.0, dof);
    const double se_b = fit.residual_sd / std::sqrt(sxx);
    const double se_a = fit.residual_sd * std::sqrt(1.0 / fit.n + mx * mx / sxx);
    fit.slope_half_width = t * se_b;
    fit.intercept_half_width = t * se_a;
  }
  return fit;
}

std::string LineFit::Summary() const {
  if (!ok()) return "line fit not computed: " + message;
  return fmt::format("y = {:.4g} + {:.4g} x, r^2 = {:.3f}, n = {}", intercept, slope, r2, n);
}

std::string_view ToString(LineFit::Status status) {
  switch (status) {
    case LineFit::Status::kOk:
      return "ok";
    case LineFit::Status::kTooFewPoints:
      return "too_few_points";
    case LineFit::Status::kConstantX:
      return "constant_x";
  }
  return {};
}

}  // namespace pbdvr::stats
