#pragma once
// Parameters at which to sample a curve (`pbdvr nurbs eval --samples`).

#include <vector>

#include "pbdvr/nurbs/curve.h"

namespace pbdvr::nurbs {

// `count` parameters evenly spaced over the curve's domain, the first exactly u_min() and the
// last exactly u_max() (never rounded past the end). Throws pbdvr::Error for count < 2.
std::vector<double> EvenParameters(const Curve& curve, int count);

}  // namespace pbdvr::nurbs
