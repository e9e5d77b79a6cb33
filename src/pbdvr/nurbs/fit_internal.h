#pragma once
// Internal pieces shared by the fitting algorithms.

#include <string>
#include <vector>

#include "pbdvr/nurbs/curve.h"
#include "pbdvr/nurbs/fit.h"

namespace pbdvr::nurbs::internal {

// Throws pbdvr::Error naming the first point that is not finite.
void RequireFinite(const Points& points, const char* what);
// Throws unless params match points, are finite, non-decreasing, start at 0 and end at 1.
void RequireParams(const Points& points, const std::vector<double>& params);
// The fits' parameters: `given` when not empty (checked, and the points must not all
// coincide), else the points parameterized by `parameterization`.
std::vector<double> ResolveParams(const Points& points, const std::vector<double>& given,
                                  Parameterization parameterization);

// Least-squares fit with a given clamped knot vector on [0, 1]: C(0) = Q0, C(1) = Qm and the
// rest in the least-squares sense (P&T 9.4.1), banded normal equations through SimplicialLDLT.
// Throws pbdvr::Error when the system is singular (a basis function without data).
Curve SolveLeastSquares(const Points& points, const std::vector<double>& params, int degree,
                        std::vector<double> knots);

// FindSpan's span of u, found by walking from `hint` when it is close (a few knots away) and
// u is inside the domain: projections and sorted parameters move little from call to call, and
// a binary search over a long knot vector misses the cache at every step.
int FindSpanFrom(int degree, const std::vector<double>& knots, int num_control_points, double u,
                 int hint);
// Curve::Evaluate with u already clamped and its span given (the same arithmetic).
Point EvaluateInSpan(const Curve& curve, double u, int span);
// Curve::Evaluate with the span searched from *span (any value; -1: no hint), updated.
Point EvaluateNear(const Curve& curve, double u, int* span);

// Curve::Derivatives into out[0..order], without allocating (the projections' inner loop); with
// span_hint, the span is searched from *span_hint and stored back (as in EvaluateNear).
void DerivativesTo(const Curve& curve, double u, int order, Eigen::Vector3d* out,
                   int* span_hint = nullptr);

// Newton projection of q onto the curve starting from u0 (stays near u0): returns the new
// parameter; *distance = |C(u) - q| which is never above |C(u0) - q|. `span` (optional) is a
// span hint carried from one call to the next (see EvaluateNear).
double ProjectLocal(const Curve& curve, const Eigen::Vector3d& q, double u0, double* distance,
                    int* span = nullptr);

// Projects every point locally from its parameter, updating params; returns the distances.
std::vector<double> ProjectAll(const Curve& curve, const Points& points,
                               std::vector<double>& params, bool keep_ends);

}  // namespace pbdvr::nurbs::internal
