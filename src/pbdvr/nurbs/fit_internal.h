#pragma once
// Internal pieces shared by the fitting algorithms.

#include <string>
#include <vector>

#include "pbdvr/nurbs/curve.h"

namespace pbdvr::nurbs::internal {

// Throws pbdvr::Error naming the first point that is not finite.
void RequireFinite(const Points& points, const char* what);
// Throws unless params match points, are finite, non-decreasing, start at 0 and end at 1.
void RequireParams(const Points& points, const std::vector<double>& params);
// The fits' parameters: `given` when not empty (checked, and the points must not all
// coincide), else the points parameterized by `parameterization`.
std::vector<double> ResolveParams(const Points& points, const std::vector<double>& given,
                                  const std::string& parameterization);

// Least-squares fit with a given clamped knot vector on [0, 1]: C(0) = Q0, C(1) = Qm and the
// rest in the least-squares sense (P&T 9.4.1), banded normal equations through SimplicialLDLT.
// Throws pbdvr::Error when the system is singular (a basis function without data).
Curve SolveLeastSquares(const Points& points, const std::vector<double>& params, int degree,
                        std::vector<double> knots);

// Curve::Derivatives into out[0..order], without allocating (the projections' inner loop).
void DerivativesTo(const Curve& curve, double u, int order, Eigen::Vector3d* out);

// Newton projection of q onto the curve starting from u0 (stays near u0): returns the new
// parameter; *distance = |C(u) - q| which is never above |C(u0) - q|.
double ProjectLocal(const Curve& curve, const Eigen::Vector3d& q, double u0, double* distance);

// Projects every point locally from its parameter, updating params; returns the distances.
std::vector<double> ProjectAll(const Curve& curve, const Points& points,
                               std::vector<double>& params, bool keep_ends);

}  // namespace pbdvr::nurbs::internal
