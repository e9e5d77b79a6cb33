#pragma once
// Distances from many points to one curve (a batch of Curve::DistanceTo).

#include <vector>

#include "pbdvr/nurbs/curve.h"

namespace pbdvr::nurbs {

// Curve::DistanceTo of every point (the same values, bit for bit): the coarse-search samples,
// which do not depend on the point, are evaluated once, and the points spread over the cores.
std::vector<double> DistancesTo(const Curve& curve, const Points& points);

}  // namespace pbdvr::nurbs
