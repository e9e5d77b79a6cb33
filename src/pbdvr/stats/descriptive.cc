#include "pbdvr/stats/descriptive.h"

#include <cmath>

#include <boost/math/distributions/students_t.hpp>

#include "pbdvr/core/error.h"

namespace pbdvr::stats {

Summary Summarize(std::span<const double> values) {
  Summary s;
  s.n = values.size();
  if (s.n == 0) return s;
  double sum = 0.0;
  for (double v : values) {
    if (!std::isfinite(v)) Fail("statistics of a non-finite value ({})", v);
    sum += v;
  }
  s.mean = sum / static_cast<double>(s.n);
  if (s.n >= 2) {
    double ss = 0.0;
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(s.n - 1));
  }
  return s;
}

double StudentTQuantile(double probability, double degrees_of_freedom) {
  if (!(probability > 0.0 && probability < 1.0) || !(degrees_of_freedom > 0.0)) {
    Fail("t quantile needs 0 < p < 1 and df > 0 (got p = {}, df = {})", probability,
         degrees_of_freedom);
  }
  return boost::math::quantile(boost::math::students_t(degrees_of_freedom), probability);
}

ConfidenceInterval MeanConfidenceInterval(std::span<const double> values, double level) {
  if (!(level > 0.0 && level < 1.0)) Fail("confidence level must be in (0, 1), got {}", level);
  const Summary s = Summarize(values);
  ConfidenceInterval ci;
  ci.mean = s.mean;
  if (!s.has_sd()) return ci;
  const double t = StudentTQuantile(0.5 + level / 2.0, static_cast<double>(s.n - 1));
  ci.half_width = t * s.sd / std::sqrt(static_cast<double>(s.n));
  ci.valid = true;
  return ci;
}

}  // namespace pbdvr::stats
