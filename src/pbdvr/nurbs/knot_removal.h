#pragma once
// Internal: knot removal (P&T A5.8) on homogeneous control points, shared by Curve and by the
// greedy removal of the error-bounded fit, which works on small windows of a long curve.

#include <vector>

#include "pbdvr/nurbs/curve.h"
#include "pbdvr/nurbs/homogeneous.h"

namespace pbdvr::nurbs::internal {

// How many knots equal u.
int Multiplicity(const std::vector<double>& knots, double u);
// Index r of the last knot equal to u (knots[r] == u < knots[r+1]); -1 when u is not a knot.
int LastIndexOf(const std::vector<double>& knots, double u);

// A5.8: tries to remove knot u `num` times with 4D tolerance `tol`; returns the number of
// removals done (knots and pw shrink by that many). Reads only knots and points within p + 1
// indices of u, so it may run on a window cut out of a longer curve whose knot count is its
// point count + p + 1. `scratch` (optional) is working storage reused from call to call.
int RemoveKnotH(int p, std::vector<double>& knots, HPoints& pw, double u, int num, double tol,
                HPoints* scratch = nullptr);

// The A5.8 / eq. 9.85 bound on the change of the curve if the interior knot u were removed
// once; reads the same window as RemoveKnotH.
double RemovalBoundH(int p, const std::vector<double>& knots, const HPoints& pw, double u,
                     HPoints* scratch = nullptr);

// Removes as many interior knots of `curve` as the bound allows, one at a time, always the knot
// with the smallest removal bound among those whose removal keeps every point's accumulated
// error bound errors[k] (point k at params[k], sorted) within `tolerance`; updates `errors`.
// P&T A9.1 with a priority queue: a removal changes only the bounds of knots within a few
// indices of it, so n knots cost O(n log n) instead of the O(n^3) of rescanning every bound.
// `params` must be sorted.
Curve RemoveKnotsWithinBound(const Curve& curve, const std::vector<double>& params,
                             std::vector<double>& errors, double tolerance);

}  // namespace pbdvr::nurbs::internal
