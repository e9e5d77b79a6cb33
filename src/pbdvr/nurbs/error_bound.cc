// Global approximation within an error bound (thesis 4.3.3; P&T 9.4.4 with knot removal 5.4).

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/nurbs/basis.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/nurbs/fit_internal.h"
#include "pbdvr/nurbs/knot_removal.h"

namespace pbdvr::nurbs {
namespace {

using internal::RemoveKnotsWithinBound;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Knot vector of the degree-1 curve through the distinct parameters (group means).
Curve PolylineThrough(const Points& points, const std::vector<double>& params,
                      std::vector<double>& errors) {
  std::vector<double> knots = {0.0, 0.0};
  Points ctrl;
  // Sized for one group per point: no regrowth (and its copies) on a million points.
  knots.reserve(points.size() + 2);
  ctrl.reserve(points.size());
  errors.assign(points.size(), 0.0);
  size_t k = 0;
  while (k < points.size()) {
    size_t end = k;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    while (end < points.size() && params[end] == params[k]) sum += points[end++];
    const Eigen::Vector3d mean = sum / static_cast<double>(end - k);
    for (size_t i = k; i < end; ++i) errors[i] = (points[i] - mean).norm();
    if (params[k] > 0.0 && params[k] < 1.0) knots.push_back(params[k]);
    ctrl.push_back(mean);
    k = end;
  }
  knots.push_back(1.0);
  knots.push_back(1.0);
  return Curve(1, std::move(knots), std::move(ctrl));
}

// The distinct interior knots of `curve`, each once, in a clamped vector of `degree`.
std::vector<double> SimpleKnots(const Curve& curve, int degree) {
  std::vector<double> knots(degree + 1, curve.u_min());
  for (const auto& [u, mult] : InteriorKnots(curve)) knots.push_back(u);
  knots.insert(knots.end(), degree + 1, curve.u_max());
  return knots;
}

struct Checked {
  Curve curve;
  std::vector<double> params, dist;
  double max_error = kInf;
};

// True when one of every 64th point is farther than tol from the curve by the projection that
// Verify makes: a quick no for most candidates Verify would reject (false decides nothing).
bool QuickReject(const Curve& curve, const Points& points, const std::vector<double>& params,
                 double tol) {
  int span = -1;
  for (size_t k = 0; k < points.size(); k += 64) {
    double d = 0.0;
    internal::ProjectLocal(curve, points[k], params[k], &d, &span);
    if (d > tol) return true;
  }
  return false;
}

Checked Verify(const Curve& curve, const Points& points, std::vector<double> params) {
  Checked c{curve, {}, {}, 0.0};
  c.dist = internal::ProjectAll(curve, points, params, false);
  for (double d : c.dist) c.max_error = std::max(c.max_error, d);
  c.params = std::move(params);
  return c;
}

}  // namespace

std::string ErrorBoundOptions::Check() const {
  if (degree < 1) return fmt::format("error-bounded fit degree {} must be at least 1", degree);
  if (!(tolerance_m > 0.0) || !std::isfinite(tolerance_m)) {
    return fmt::format("error bound E = {} must be positive (metres)", tolerance_m);
  }
  if (ToString(parameterization).empty()) {
    return "error-bounded fit parameterization must be chord, centripetal or uniform";
  }
  if (max_refinements < 0) return "max refinements must be >= 0";
  return {};
}

void ErrorBoundOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.Add(section, "degree", &degree, "final curve degree p");
  registry.Add(section, "tolerance", &tolerance_m,
               "error bound E: largest distance of a point to the curve (m)");
  registry.AddEnum(section, "parameterization", &parameterization, kParameterizationNames,
                   "parameters of the data points");
  registry.Add(section, "max_refinements", &max_refinements,
               "extra-knot passes when the final refit exceeds E");
}

FitResult FitWithinErrorBound(const ErrorBoundOptions& options, const Points& points,
                              const std::vector<double>& given_params) {
  if (const std::string e = options.Check(); !e.empty()) throw Error(e);
  internal::RequireFinite(points, "error-bounded fit");
  if (points.size() < 2)
    Fail("error-bounded fit: at least 2 points are needed (got {})", points.size());
  std::vector<double> params =
      internal::ResolveParams(points, given_params, options.parameterization);
  const double tol = options.tolerance_m;
  const int p_final = options.degree;
  std::vector<double> errors;
  Curve curve = PolylineThrough(points, params, errors);
  if (curve.num_control_points() < 2) Fail("error-bounded fit: the points have one parameter");
  // The polyline ends must be the data ends (clamped): the mean of a group at 0 or 1 is fine.
  for (int deg = 1;; ++deg) {
    curve = RemoveKnotsWithinBound(curve, params, errors, tol);
    if (deg >= p_final) break;
    // Raise the degree and refit (P&T 9.4.4 loop body). The refit uses the surviving knots at
    // multiplicity one (the smoothest raised curve, and fewer unknowns than the elevated knot
    // vector of P&T); when that system is singular, the elevated knots; when both are, the
    // elevated curve itself (same shape, same errors).
    Curve raised = curve.ElevateDegree(1);
    bool refitted = false;
    for (const std::vector<double>& knots : {SimpleKnots(curve, deg + 1), raised.knots()}) {
      try {
        Curve refit = internal::SolveLeastSquares(points, params, deg + 1, knots);
        std::vector<double> projected = params;
        errors = internal::ProjectAll(refit, points, projected, true);
        // Projection may reorder points with equal parameters by round-off: keep them sorted.
        if (std::is_sorted(projected.begin(), projected.end())) params = projected;
        curve = std::move(refit);
        refitted = true;
        break;
      } catch (const Error&) {
      }
    }
    if (!refitted) curve = std::move(raised);
  }
  // Candidates, best first: a least-squares refit on the final knots (closest and smoothest),
  // the same with knots added where it exceeds E, the removal-only curve (within the bound by
  // construction, checked anyway), and last the starting polyline raised to degree p.
  // The removal-only curve is projected only when it is needed (the refit is usually within E,
  // and that projection took 0.6 s of the 1e6-point capture fit); `curve` and `params` do not
  // change before then, so the check and the result are the same.
  Checked best;
  int refinements = 0;
  std::vector<double> knots = curve.knots();
  std::vector<double> previous;  // knots before the last refinement
  Checked last;                  // the last successful refit
  bool one_at_a_time = false;    // after a refinement made the system singular
  for (; refinements <= options.max_refinements; ++refinements) {
    Checked refit;
    try {
      refit = Verify(internal::SolveLeastSquares(points, params, p_final, knots), points, params);
    } catch (const Error&) {
      if (previous.empty() || one_at_a_time) break;
      // Too many knots at once: go back and add only the worst span's knot per pass.
      knots = previous;
      one_at_a_time = true;
      refit = last;
    }
    if (refit.max_error <= tol) {
      best = std::move(refit);
      break;
    }
    // Insert a knot in the middle of each span that holds a point beyond E (when both halves
    // keep data), worst span first, and retry.
    std::vector<std::pair<double, double>> extra;  // (error, knot)
    for (size_t k = 0; k < points.size(); ++k) {
      if (refit.dist[k] <= tol) continue;
      const int span =
          FindSpan(p_final, knots, static_cast<int>(knots.size()) - p_final - 1, params[k]);
      const double a = knots[span], b = knots[span + 1], mid = 0.5 * (a + b);
      const auto lo = std::lower_bound(params.begin(), params.end(), a);
      const auto at = std::lower_bound(params.begin(), params.end(), mid);
      const auto hi = std::lower_bound(params.begin(), params.end(), b);
      if (b - a > 1e-9 && lo != at && at != hi) extra.emplace_back(refit.dist[k], mid);
    }
    if (extra.empty()) break;
    std::sort(extra.begin(), extra.end(), std::greater<>());
    if (one_at_a_time) extra.resize(1);
    previous = knots;
    last = refit;
    // Each new knot once, and none already there (a sorted merge, not a search per knot).
    std::vector<double> added;
    added.reserve(extra.size());
    for (const auto& [err, u] : extra) added.push_back(u);
    std::sort(added.begin(), added.end());
    added.erase(std::unique(added.begin(), added.end()), added.end());
    std::vector<double> merged;
    merged.reserve(knots.size() + added.size());
    std::set_difference(added.begin(), added.end(), knots.begin(), knots.end(),
                        std::back_inserter(merged));
    merged.insert(merged.end(), knots.begin(), knots.end());
    std::sort(merged.begin(), merged.end());
    knots = std::move(merged);
  }
  // The refit is usually well inside E: spend the slack on more removals at degree p, refitting
  // after each pass, while the refit stays within E.
  for (int pass = 0; pass < 8 && best.max_error <= tol; ++pass) {
    std::vector<double> slack_errors = best.dist;
    std::vector<double> pass_params = best.params;
    if (!std::is_sorted(pass_params.begin(), pass_params.end())) break;
    const Curve fewer = RemoveKnotsWithinBound(best.curve, pass_params, slack_errors, tol);
    if (fewer.num_control_points() == best.curve.num_control_points()) break;
    try {
      const Curve fit = internal::SolveLeastSquares(points, pass_params, p_final, fewer.knots());
      if (QuickReject(fit, points, pass_params, tol)) break;
      Checked refit = Verify(fit, points, pass_params);
      if (!(refit.max_error <= tol)) break;
      best = std::move(refit);
    } catch (const Error&) {
      break;
    }
  }
  if (!(best.max_error <= tol)) {
    Checked removal_only = Verify(curve, points, params);
    if (removal_only.max_error <= tol) best = std::move(removal_only);
  }
  if (!(best.max_error <= tol)) {
    std::vector<double> unused;
    std::vector<double> start_params =
        given_params.empty() ? ParameterizePoints(points, options.parameterization) : given_params;
    // E below the data's own scatter: as many control points as points (interpolation when the
    // parameters are distinct), then the starting polyline.
    try {
      const int count = static_cast<int>(points.size());
      if (count >= p_final + 1) {
        Checked dense = Verify(
            internal::SolveLeastSquares(points, start_params, p_final,
                                        CenteredLeastSquaresKnots(start_params, p_final, count)),
            points, start_params);
        if (dense.max_error < best.max_error) best = std::move(dense);
      }
    } catch (const Error&) {
    }
    Checked polyline =
        Verify(PolylineThrough(points, start_params, unused).ElevateDegree(p_final - 1), points,
               start_params);
    if (polyline.max_error < best.max_error) best = std::move(polyline);
  }
  // P&T 9.4.4 also describe the opposite strategy: start from few control points and add until
  // within E. Knot removal is greedy and can keep far more control points than needed (then the
  // curve wobbles between demonstrations), so the smallest least-squares fit (knots by eq. 9.69)
  // that is within E wins when it uses fewer control points.
  {
    const std::vector<double> start_params =
        given_params.empty() ? ParameterizePoints(points, options.parameterization) : given_params;
    const int limit = std::min<int>(
        best.curve.empty() ? static_cast<int>(points.size()) : best.curve.num_control_points(),
        static_cast<int>(points.size()));
    for (int count = p_final + 1; count < limit && count <= p_final + 64; ++count) {
      try {
        const auto knots_c = CenteredLeastSquaresKnots(start_params, p_final, count);
        Curve fit = internal::SolveLeastSquares(points, start_params, p_final, knots_c);
        if (QuickReject(fit, points, start_params, tol)) continue;
        Checked c = Verify(fit, points, start_params);
        if (c.max_error <= tol) {
          best = std::move(c);
          break;
        }
      } catch (const Error&) {
      }
    }
  }
  FitResult result;
  result.curve = best.curve;
  result.params = best.params;
  result.num_control_points = best.curve.num_control_points();
  double sum2 = 0.0;
  for (double d : best.dist) sum2 += d * d;
  result.max_error_m = best.max_error;
  result.rms_error_m = std::sqrt(sum2 / best.dist.size());
  result.iterations = refinements;
  if (best.max_error <= tol) {
    result.status = FitStatus::kOk;
    result.message = fmt::format("within E = {} m", tol);
  } else {
    result.status = FitStatus::kToleranceNotMet;
    result.message = fmt::format("largest error {:.6g} m exceeds E = {} m", best.max_error, tol);
  }
  return result;
}

}  // namespace pbdvr::nurbs
