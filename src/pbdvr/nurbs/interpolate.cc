// Global curve interpolation (P&T 9.2.1 and 9.2.2) and point parameterization.

#include <cmath>

#include <Eigen/SparseLU>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/nurbs/basis.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/nurbs/fit_internal.h"

namespace pbdvr::nurbs {

namespace internal {

void RequireFinite(const Points& points, const char* what) {
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) Fail("{}: point {} has a coordinate that is not finite", what, i);
  }
}

void RequireParams(const Points& points, const std::vector<double>& params) {
  if (params.size() != points.size()) {
    Fail("curve fit: {} parameters for {} points", params.size(), points.size());
  }
  for (size_t i = 0; i < params.size(); ++i) {
    if (!std::isfinite(params[i])) Fail("curve fit: parameter {} is not finite", i);
    if (i > 0 && params[i] < params[i - 1]) Fail("curve fit: parameters decrease at point {}", i);
  }
  if (params.front() != 0.0 || params.back() != 1.0) {
    Fail("curve fit: parameters must run from 0 to 1 (got {} to {})", params.front(),
         params.back());
  }
}

std::vector<double> ResolveParams(const Points& points, const std::vector<double>& given,
                                  Parameterization parameterization) {
  if (given.empty()) return ParameterizePoints(points, parameterization);
  RequireParams(points, given);
  bool distinct = false;
  for (const auto& q : points) distinct = distinct || (q - points[0]).norm() > 0.0;
  if (!distinct) Fail("curve fit: all {} points coincide", points.size());
  return given;
}

}  // namespace internal

std::vector<double> ParameterizePoints(const Points& points, Parameterization method) {
  if (points.size() < 2) Fail("curve fit: at least 2 points are needed (got {})", points.size());
  internal::RequireFinite(points, "curve fit");
  const size_t m = points.size() - 1;
  std::vector<double> u(points.size(), 0.0);
  if (method == Parameterization::kUniform) {
    for (size_t k = 0; k <= m; ++k) u[k] = static_cast<double>(k) / m;
    return u;
  }
  const bool centripetal = method == Parameterization::kCentripetal;
  if (!centripetal && method != Parameterization::kChord) {
    Fail("unknown parameterization {} (chord, centripetal or uniform)", static_cast<int>(method));
  }
  double total = 0.0;
  std::vector<double> step(m + 1, 0.0);
  for (size_t k = 1; k <= m; ++k) {
    const double d = (points[k] - points[k - 1]).norm();
    step[k] = centripetal ? std::sqrt(d) : d;
    total += step[k];
  }
  if (!(total > 0.0)) Fail("curve fit: all {} points coincide", points.size());
  for (size_t k = 1; k < m; ++k) u[k] = u[k - 1] + step[k] / total;
  u[m] = 1.0;
  for (size_t k = 1; k < m; ++k) u[k] = std::min(u[k], 1.0);
  return u;
}

std::string InterpolationOptions::Check() const {
  if (degree < 1) return "interpolation degree must be at least 1";
  if (parameterization != Parameterization::kChord &&
      parameterization != Parameterization::kCentripetal) {
    return "interpolation parameterization must be chord or centripetal";
  }
  if (use_end_tangents && degree < 2) return "end tangents need degree 2 or more";
  if (use_end_tangents && (!start_tangent.allFinite() || !end_tangent.allFinite())) {
    return "end tangents must be finite";
  }
  return {};
}

void InterpolationOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.Add(section, "degree", &degree, "curve degree p");
  registry.AddEnum(section, "parameterization", &parameterization, kChordOrCentripetalNames,
                   "parameters of the data points");
  registry.Add(section, "use_end_tangents", &use_end_tangents,
               "also match the start and end tangents");
}

Curve Interpolate(const InterpolationOptions& options, const Points& points) {
  if (const std::string e = options.Check(); !e.empty()) throw Error(e);
  if (points.size() < 2)
    Fail("interpolation: at least 2 points are needed (got {})", points.size());
  internal::RequireFinite(points, "interpolation");
  for (size_t k = 1; k < points.size(); ++k) {
    if ((points[k] - points[k - 1]).norm() <= 1e-12 * (1.0 + points[k].norm())) {
      Fail("interpolation: points {} and {} coincide", k - 1, k);
    }
  }
  const std::vector<double> ub = ParameterizePoints(points, options.parameterization);
  const int m = static_cast<int>(points.size()) - 1;
  const bool tangents = options.use_end_tangents;
  const int n = tangents ? m + 2 : m;
  const int p = std::min(options.degree, n);
  std::vector<double> knots(n + p + 2, 0.0);
  for (int i = n + 1; i < n + p + 2; ++i) knots[i] = 1.0;
  if (tangents) {
    // P&T (9.22): u_{j+p+1} = (1/p) sum_{i=j}^{j+p-1} ub_i, j = 0..m-p+1.
    for (int j = 0; j <= m - p + 1; ++j) {
      double s = 0.0;
      for (int i = j; i <= j + p - 1; ++i) s += ub[i];
      knots[j + p + 1] = s / p;
    }
  } else {
    // P&T (9.8): averaging.
    for (int j = 1; j <= n - p; ++j) {
      double s = 0.0;
      for (int i = j; i <= j + p - 1; ++i) s += ub[i];
      knots[j + p] = s / p;
    }
  }
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixXd rhs(n + 1, 3);
  int row = 0;
  auto add_row = [&](double u, int order, const Eigen::Vector3d& value) {
    const int span = FindSpan(p, knots, n + 1, u);
    const Eigen::MatrixXd d = BasisDerivatives(span, u, p, order, knots);
    for (int j = 0; j <= p; ++j) triplets.emplace_back(row, span - p + j, d(order, j));
    rhs.row(row++) = value.transpose();
  };
  add_row(0.0, 0, points[0]);
  if (tangents) add_row(0.0, 1, options.start_tangent);
  for (int k = 1; k < m; ++k) add_row(ub[k], 0, points[k]);
  if (tangents) add_row(1.0, 1, options.end_tangent);
  add_row(1.0, 0, points[m]);
  Eigen::SparseMatrix<double> a(n + 1, n + 1);
  a.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(a);
  if (lu.info() != Eigen::Success) Fail("interpolation: the system is singular");
  const Eigen::MatrixXd x = lu.solve(rhs);
  Points ctrl(n + 1);
  for (int i = 0; i <= n; ++i) ctrl[i] = x.row(i).transpose();
  internal::RequireFinite(ctrl, "interpolation result");
  return Curve(p, std::move(knots), std::move(ctrl));
}

}  // namespace pbdvr::nurbs
