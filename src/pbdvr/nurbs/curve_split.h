#pragma once
// Splitting a curve into pieces and joining pieces back into one curve (the collision repair
// replaces a section of a demonstrated curve this way).

#include <utility>
#include <vector>

#include "pbdvr/nurbs/curve.h"

namespace pbdvr::nurbs {

// Splits a curve at u (interior) into the pieces on [u_min, u] and [u, u_max] (knot insertion
// to full multiplicity): both pieces together are the same curve.
std::pair<Curve, Curve> SplitCurve(const Curve& curve, double u);
// Joins curves of equal degree whose domains and end points meet (the first's end is the
// second's start): one curve, C0 at the joins.
Curve JoinCurves(const std::vector<Curve>& pieces);

}  // namespace pbdvr::nurbs
