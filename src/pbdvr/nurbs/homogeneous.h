#pragma once
// Internal: control points in homogeneous form (w x, w y, w z, w), the space in which knot
// insertion, removal and degree elevation of rational curves are linear.

#include <vector>

#include <Eigen/Core>

#include "pbdvr/nurbs/curve.h"

namespace pbdvr::nurbs::internal {

using HPoints = std::vector<Eigen::Vector4d>;

inline HPoints ToHomogeneous(const Curve& c) {
  HPoints pw(c.num_control_points());
  for (int i = 0; i < c.num_control_points(); ++i) {
    const double w = c.weights()[i];
    pw[i] << w * c.control_points()[i], w;
  }
  return pw;
}

inline Curve FromHomogeneous(int degree, std::vector<double> knots, const HPoints& pw,
                             bool rational) {
  Points pts(pw.size());
  std::vector<double> w;
  if (rational) w.resize(pw.size());
  for (size_t i = 0; i < pw.size(); ++i) {
    pts[i] = pw[i].head<3>() / pw[i][3];
    if (rational) w[i] = pw[i][3];
  }
  return Curve(degree, std::move(knots), std::move(pts), std::move(w));
}

}  // namespace pbdvr::nurbs::internal
