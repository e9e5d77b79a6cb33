#pragma once
// Rational B-spline (NURBS) curves in 3D (thesis eq. 4.7 and appendix A; Piegl & Tiller).
// A Curve has any degree p >= 1, a clamped knot vector (p+1 equal knots at each end), n+1
// control points and n+1 positive weights (all 1 for a non-rational curve). The domain is
// [knots.front(), knots.back()]: [0, 1] for every curve this module fits. Units are those of the
// control points (metres everywhere in pbdvr).

#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pbdvr::nurbs {

using Point = Eigen::Vector3d;
using Points = std::vector<Eigen::Vector3d>;

class Curve {
 public:
  Curve() = default;  // empty (num_control_points() == 0); only assignable
  // Throws pbdvr::Error when the data are inconsistent: degree < 1, knots.size() != n + p + 2,
  // decreasing or non-clamped knots, an empty domain, interior knot multiplicity > p, fewer than
  // p + 1 control points, non-finite values, or weights that are not positive (weights may be
  // empty: all 1).
  Curve(int degree, std::vector<double> knots, Points control_points,
        std::vector<double> weights = {});

  int degree() const { return degree_; }
  const std::vector<double>& knots() const { return knots_; }
  const Points& control_points() const { return points_; }
  const std::vector<double>& weights() const { return weights_; }  // always one per point
  int num_control_points() const { return static_cast<int>(points_.size()); }
  bool empty() const { return points_.empty(); }
  bool is_rational() const;  // some weight differs from 1
  double u_min() const { return knots_.front(); }
  double u_max() const { return knots_.back(); }

  // C(u); u is clamped to the domain.
  Point Evaluate(double u) const;
  // C(u), C'(u), ..., C^(order)(u) with respect to u (A4.2 for rational curves).
  std::vector<Eigen::Vector3d> Derivatives(double u, int order) const;
  // |C' x C''| / |C'|^3 (1/m); 0 where C' vanishes.
  double Curvature(double u) const;

  // The parameter interval [u_i, u_{i+p+1}] outside which control point i has no influence.
  std::pair<double, double> InfluenceInterval(int index) const;
  // Moves control point `index` by `delta` (local modification: only the spans of
  // InfluenceInterval(index) change). Throws pbdvr::Error for an index out of range.
  void MoveControlPoint(int index, const Eigen::Vector3d& delta);
  void SetControlPoint(int index, const Point& position);
  // Every control point mapped through `a_from_b` (NURBS are invariant under rigid and affine
  // maps): the curve expressed in frame a when it was in frame b.
  Curve Transformed(const Eigen::Isometry3d& a_from_b) const;

  // Knot insertion (A5.1): the same curve with `u` inserted `times` more times (the resulting
  // multiplicity is capped at p). Throws for u outside the open domain.
  Curve InsertKnot(double u, int times = 1) const;
  // Knot removal (A5.8): removes the interior knot `u` up to `times` times while each removal
  // keeps the curve within `tolerance` of the original (the A5.8 bound, valid for rational
  // curves through the weight factor). Returns the curve and sets *removed to how many times
  // the knot was actually removed.
  Curve RemoveKnot(double u, int times, double tolerance, int* removed) const;
  // The upper bound of A5.8 / eq. 9.85 on max |C(u) - C'(u)| if knot `u` were removed once
  // (non-rational curves; for rational curves it bounds the homogeneous control points).
  double KnotRemovalErrorBound(double u) const;
  // Degree elevation by `times` (A5.9 result): the same curve with degree p + times.
  Curve ElevateDegree(int times = 1) const;
  // The curve run backwards: R(u) = C(u_min + u_max - u).
  Curve Reversed() const;

  // Closest point (P&T 6.1: coarse search over every span, then Newton with clamping). Returns
  // the parameter; *distance (if given) is |C(u) - q|.
  double ClosestParameter(const Point& q, double* distance = nullptr) const;
  double DistanceTo(const Point& q) const;

  // Arc length between two parameters (Gauss-Legendre per knot span, subdivided).
  double ArcLength(double u0, double u1) const;
  double Length() const { return ArcLength(u_min(), u_max()); }
  // `count` >= 2 parameters at equal arc-length spacing, both ends included.
  std::vector<double> EqualArcLengthParameters(int count) const;
  // The parameter at each arc length s[i] from u_min() (clamped to the curve's ends): one
  // table of the arc length, then Newton per value; fastest when s ascends.
  std::vector<double> ParametersAtArcLengths(const std::vector<double>& s) const;
  // Largest curvature over the domain (dense sampling, 64 samples per non-empty span).
  double MaxCurvature() const;
  // Integral of |C''(s)|^2 ds with respect to arc length (1/m): 0 for a straight line; the
  // "bending energy" used in the report to compare smoothness.
  double BendingEnergy() const;

 private:
  int degree_ = 0;
  std::vector<double> knots_;
  Points points_;
  std::vector<double> weights_;
};

// Distinct interior knots with their multiplicities.
std::vector<std::pair<double, int>> InteriorKnots(const Curve& curve);

}  // namespace pbdvr::nurbs
