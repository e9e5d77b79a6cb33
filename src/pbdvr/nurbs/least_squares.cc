// Least-squares curve approximation with clamped ends (thesis eq. 4.9; P&T 9.4.1).

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/SparseCholesky>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/nurbs/basis.h"
#include "pbdvr/nurbs/basis_loop.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/nurbs/fit_internal.h"

namespace pbdvr::nurbs {
namespace internal {

namespace {

// The next point's span: parameters usually increase, so walk on from the last span (the span
// FindSpan gives, the last one with knots[span] <= u); otherwise, and at the right end, search.
int NextSpan(int p, const std::vector<double>& knots, int n, double u, int span) {
  if (u >= knots[n + 1] || u < knots[span]) return FindSpan(p, knots, n + 1, u);
  while (span < n && knots[span + 1] <= u) ++span;
  return span;
}

// N^T N by band (band(i, d) = row i, column i + d of the unknowns P_1..P_{n-1}) and N^T R,
// summed over the points 1..m-1 in order, at run-time degree p (P = 0) or compile-time P. With P
// fixed, the entries a run of points in one span adds to are held in locals from the run's first
// point to its last: each entry still receives the same products in the same order (the same
// bits), without a store and reload per point.
template <int P>
void AccumulateNormalEquations(const Points& points, const std::vector<double>& params, int p_rt,
                               const std::vector<double>& knots, Eigen::MatrixXd& band,
                               Eigen::MatrixXd& rhs) {
  const int p = P > 0 ? P : p_rt;
  const int n = static_cast<int>(knots.size()) - p - 2;
  const int m = static_cast<int>(points.size()) - 1;
  const Eigen::Vector3d q0 = points.front(), qm = points.back();
  int span = p;
  if constexpr (P == 0) {
    std::vector<double> basis_v(p + 1), left_v(p + 1), right_v(p + 1);
    double* basis = basis_v.data();
    double* left = left_v.data();
    double* right = right_v.data();
    for (int k = 1; k < m; ++k) {
      const double u = params[k];
      span = NextSpan(p, knots, n, u, span);
      BasisFunctionsLoop<0>(span, u, p, knots.data(), basis, left, right);
      Eigen::Vector3d r = points[k];
      const int first = span - p;
      if (first == 0) r -= basis[0] * q0;
      if (span == n) r -= basis[p] * qm;
      for (int a = 0; a <= p; ++a) {
        const int ia = first + a;
        if (ia < 1 || ia > n - 1) continue;
        rhs.row(ia - 1) += basis[a] * r.transpose();
        for (int b = a; b <= p; ++b) {
          const int ib = first + b;
          if (ib > n - 1) break;
          band(ia - 1, ib - ia) += basis[a] * basis[b];
        }
      }
    }
  } else {
    // Locals, not heap buffers: the compiler then knows no store to them changes a knot.
    double basis[P + 1], left[P + 1], right[P + 1];
    double acc[P + 1][P + 1], racc[P + 1][3];
    int k = 1;
    while (k < m) {
      span = NextSpan(p, knots, n, params[k], span);
      const int first = span - p;
      // The entries of this span: a runs over the unknowns P_{first+a} (1 <= first + a <= n - 1),
      // b from a over those up to P_{n-1}.
      const int a0 = std::max(0, 1 - first), a1 = std::min(p, n - 1 - first);
      for (int a = a0; a <= a1; ++a) {
        for (int c = 0; c < 3; ++c) racc[a][c] = rhs(first + a - 1, c);
        for (int b = a; b <= a1; ++b) acc[a][b] = band(first + a - 1, b - a);
      }
      // The run: the points from k on whose span is this one. Inside the curve (every P_{first+a}
      // unknown, neither end point in the residual) the loops have fixed bounds, so they unroll.
      if (a0 == 0 && a1 == P && first != 0 && span != n) {
        for (;;) {
          const double u = params[k];
          BasisFunctionsLoop<P>(span, u, p, knots.data(), basis, left, right);
          const Eigen::Vector3d& r = points[k];
          for (int a = 0; a <= P; ++a) {
            for (int c = 0; c < 3; ++c) racc[a][c] += basis[a] * r[c];
            for (int b = a; b <= P; ++b) acc[a][b] += basis[a] * basis[b];
          }
          if (++k >= m || NextSpan(p, knots, n, params[k], span) != span) break;
        }
      } else {
        for (;;) {
          const double u = params[k];
          BasisFunctionsLoop<P>(span, u, p, knots.data(), basis, left, right);
          Eigen::Vector3d r = points[k];
          if (first == 0) r -= basis[0] * q0;
          if (span == n) r -= basis[p] * qm;
          for (int a = a0; a <= a1; ++a) {
            for (int c = 0; c < 3; ++c) racc[a][c] += basis[a] * r[c];
            for (int b = a; b <= a1; ++b) acc[a][b] += basis[a] * basis[b];
          }
          if (++k >= m || NextSpan(p, knots, n, params[k], span) != span) break;
        }
      }
      for (int a = a0; a <= a1; ++a) {
        for (int c = 0; c < 3; ++c) rhs(first + a - 1, c) = racc[a][c];
        for (int b = a; b <= a1; ++b) band(first + a - 1, b - a) = acc[a][b];
      }
    }
  }
}

void AccumulateNormalEquations(const Points& points, const std::vector<double>& params, int p,
                               const std::vector<double>& knots, Eigen::MatrixXd& band,
                               Eigen::MatrixXd& rhs) {
  internal::AtCompileTimeDegree<4>(p, [&](auto degree) {
    AccumulateNormalEquations<decltype(degree)::value>(points, params, p, knots, band, rhs);
  });
}

}  // namespace

Curve SolveLeastSquares(const Points& points, const std::vector<double>& params, int degree,
                        std::vector<double> knots) {
  const int p = degree;
  const int n = static_cast<int>(knots.size()) - p - 2;
  const int m = static_cast<int>(points.size()) - 1;
  const Eigen::Vector3d q0 = points.front(), qm = points.back();
  Points ctrl(n + 1);
  ctrl.front() = q0;
  ctrl.back() = qm;
  const int unknowns = n - 1;
  if (unknowns > 0) {
    // N^T N is banded (half-bandwidth p): accumulate it densely by band, then solve sparse.
    Eigen::MatrixXd band = Eigen::MatrixXd::Zero(unknowns, p + 1);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(unknowns, 3);
    AccumulateNormalEquations(points, params, p, knots, band, rhs);
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(static_cast<size_t>(unknowns) * (2 * p + 1));
    for (int i = 0; i < unknowns; ++i) {
      for (int d = 0; d <= p && i + d < unknowns; ++d) {
        if (band(i, d) == 0.0) continue;
        triplets.emplace_back(i + d, i, band(i, d));
        if (d > 0) triplets.emplace_back(i, i + d, band(i, d));
      }
    }
    Eigen::SparseMatrix<double> ntn(unknowns, unknowns);
    ntn.setFromTriplets(triplets.begin(), triplets.end());
    // Natural ordering: a banded matrix factors without fill-in outside its band.
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>>
        ldlt;
    ldlt.compute(ntn);
    bool singular = ldlt.info() != Eigen::Success;
    if (!singular) {
      // A pivot that is tiny relative to its own diagonal entry means that basis function is
      // (nearly) a combination of the others over the data: no unique solution.
      const Eigen::VectorXd d = ldlt.vectorD();
      const Eigen::VectorXd diag = ntn.diagonal();
      for (int i = 0; i < unknowns && !singular; ++i) {
        const double di = d[i], ai = diag[i];
        singular = !(ai > 0.0) || !(di > 1e-13 * ai);
      }
    }
    if (singular) {
      Fail(
          "least-squares fit: the normal equations are singular ({} control points for {} "
          "points: some knot span has too few data points; use fewer control points)",
          n + 1, m + 1);
    }
    const Eigen::MatrixXd x = ldlt.solve(rhs);
    for (int i = 1; i < n; ++i) ctrl[i] = x.row(i - 1).transpose();
  }
  RequireFinite(ctrl, "least-squares result");
  return Curve(p, std::move(knots), std::move(ctrl));
}

double ProjectLocal(const Curve& curve, const Eigen::Vector3d& q, double u0, double* distance,
                    int* span) {
  int local = -1;
  if (!span) span = &local;
  double u = u0;
  // d[0] is C(u0) with Evaluate's arithmetic (the same basis recurrence and sums): no separate
  // evaluation for the starting distance.
  Eigen::Vector3d d[3];
  DerivativesTo(curve, u, 2, d, span);
  double best = (d[0] - q).norm();
  for (int it = 0; it < 12; ++it) {
    if (it > 0) DerivativesTo(curve, u, 2, d, span);
    const Eigen::Vector3d diff = d[0] - q;
    const double f = d[1].dot(diff);
    const double fp = d[2].dot(diff) + d[1].squaredNorm();
    if (!(std::abs(fp) > 1e-300)) break;
    const double next = std::clamp(u - f / fp, curve.u_min(), curve.u_max());
    const double dist = (EvaluateNear(curve, next, span) - q).norm();
    if (!(dist < best)) break;
    const double step = std::abs(next - u);
    u = next;
    best = dist;
    if (step < 1e-14) break;
  }
  if (distance) *distance = best;
  return u;
}

std::vector<double> ProjectAll(const Curve& curve, const Points& points,
                               std::vector<double>& params, bool keep_ends) {
  std::vector<double> dist(points.size());
  int span = -1;  // carried from point to point: their parameters are close
  for (size_t k = 0; k < points.size(); ++k) {
    if (keep_ends && (k == 0 || k + 1 == points.size())) {
      dist[k] = (curve.Evaluate(params[k]) - points[k]).norm();
      continue;
    }
    params[k] = ProjectLocal(curve, points[k], params[k], &dist[k], &span);
  }
  return dist;
}

}  // namespace internal

namespace {

// Knots at the parameters interpolated at fractional index x_j = j d - shift (P&T 9.69 with
// shift 1).
std::vector<double> PlacedKnots(const std::vector<double>& params, int degree, int count,
                                double shift) {
  const int p = degree;
  const int n = count - 1;
  const int m = static_cast<int>(params.size()) - 1;
  if (n < p) Fail("least-squares fit: {} control points are too few for degree {}", count, p);
  if (m < n) {
    Fail("least-squares fit: {} points are fewer than the {} control points", m + 1, count);
  }
  std::vector<double> knots(n + p + 2, 0.0);
  for (int i = n + 1; i < n + p + 2; ++i) knots[i] = 1.0;
  const double d = static_cast<double>(m + 1) / (n - p + 1);
  for (int j = 1; j <= n - p; ++j) {
    const double x = j * d - shift;
    const int i = std::clamp(static_cast<int>(std::floor(x)), 0, m - 1);
    const double alpha = x - i;
    knots[p + j] = (1.0 - alpha) * params[i] + alpha * params[i + 1];
  }
  return knots;
}

void RequireValidKnots(const std::vector<double>& knots, int degree, size_t num_points) {
  const int n = static_cast<int>(knots.size()) - degree - 2;
  int mult = 0;
  for (int i = degree + 1; i <= n; ++i) {
    mult = (i > degree + 1 && knots[i] == knots[i - 1]) ? mult + 1 : 1;
    if (!(knots[i] > 0.0 && knots[i] < 1.0) || mult > degree) {
      Fail(
          "least-squares fit: too many points share a parameter for {} control points ({} "
          "points); use fewer control points",
          n + 1, num_points);
    }
  }
}

}  // namespace

std::vector<double> LeastSquaresKnots(const std::vector<double>& params, int degree,
                                      int num_control_points) {
  return PlacedKnots(params, degree, num_control_points, 1.0);
}

std::vector<double> CenteredLeastSquaresKnots(const std::vector<double>& params, int degree,
                                              int num_control_points) {
  return PlacedKnots(params, degree, num_control_points, 0.5);
}

std::string LeastSquaresOptions::Check() const {
  if (degree < 1) return fmt::format("least-squares degree {} must be at least 1", degree);
  if (num_control_points < degree + 1) {
    return fmt::format("least squares needs at least degree + 1 = {} control points (got {})",
                       degree + 1, num_control_points);
  }
  if (ToString(parameterization).empty()) {
    return "least-squares parameterization must be chord, centripetal or uniform";
  }
  if (parameter_correction_iterations < 0) return "parameter correction iterations must be >= 0";
  if (ToString(knot_placement).empty()) {
    return "knot placement must be centered or piegl";
  }
  return {};
}

void LeastSquaresOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.Add(section, "degree", &degree, "curve degree p");
  registry.Add(section, "control_points", &num_control_points, "number of control points n+1");
  registry.AddEnum(section, "parameterization", &parameterization, kParameterizationNames,
                   "parameters of the data points");
  registry.Add(section, "parameter_correction", &parameter_correction_iterations,
               "re-project points and refit this many times (0: off)");
  registry.AddEnum(section, "knot_placement", &knot_placement, kKnotPlacementNames,
                   "interior knots: eq. 9.69 centered (symmetric) or as printed");
}

std::string FitResult::summary() const {
  return fmt::format("degree {} curve with {} control points, max error {:.6g} m, rms {:.6g} m{}",
                     curve.degree(), num_control_points, max_error_m, rms_error_m,
                     status == FitStatus::kOk ? "" : " (" + message + ")");
}

FitResult FitLeastSquares(const LeastSquaresOptions& options, const Points& points,
                          const std::vector<double>& given_params) {
  if (const std::string e = options.Check(); !e.empty()) throw Error(e);
  internal::RequireFinite(points, "least-squares fit");
  if (static_cast<int>(points.size()) < options.num_control_points) {
    Fail("least-squares fit: {} points are fewer than the {} control points", points.size(),
         options.num_control_points);
  }
  std::vector<double> params =
      internal::ResolveParams(points, given_params, options.parameterization);
  const int p = options.degree;
  std::vector<double> knots =
      options.knot_placement == KnotPlacement::kPiegl
          ? LeastSquaresKnots(params, p, options.num_control_points)
          : CenteredLeastSquaresKnots(params, p, options.num_control_points);
  RequireValidKnots(knots, p, points.size());
  FitResult result;
  result.curve = internal::SolveLeastSquares(points, params, p, knots);
  for (int it = 0; it < options.parameter_correction_iterations; ++it) {
    internal::ProjectAll(result.curve, points, params, true);
    std::sort(params.begin(), params.end());  // projection keeps order except for round-off
    result.curve = internal::SolveLeastSquares(points, params, p, knots);
    result.iterations = it + 1;
  }
  std::vector<double> projected = params;
  const std::vector<double> dist = internal::ProjectAll(result.curve, points, projected, false);
  double sum2 = 0.0;
  for (double d : dist) {
    result.max_error_m = std::max(result.max_error_m, d);
    sum2 += d * d;
  }
  result.rms_error_m = std::sqrt(sum2 / dist.size());
  result.params = std::move(params);
  result.num_control_points = result.curve.num_control_points();
  result.message = "least-squares fit";
  return result;
}

Deviation MeasureDeviation(const Curve& curve, const Points& points) {
  Deviation d;
  double sum2 = 0.0;
  for (size_t k = 0; k < points.size(); ++k) {
    const double e = curve.DistanceTo(points[k]);
    if (e > d.max_m || d.worst_index < 0) d.max_m = e, d.worst_index = static_cast<int>(k);
    sum2 += e * e;
  }
  if (!points.empty()) d.rms_m = std::sqrt(sum2 / points.size());
  return d;
}

std::string_view ToString(FitStatus status) {
  switch (status) {
    case FitStatus::kOk:
      return "ok";
    case FitStatus::kToleranceNotMet:
      return "tolerance_not_met";
  }
  return {};
}

}  // namespace pbdvr::nurbs
