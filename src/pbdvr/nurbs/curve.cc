#include "pbdvr/nurbs/curve.h"

#include <algorithm>
#include <cmath>

#include "pbdvr/core/error.h"
#include "pbdvr/nurbs/basis.h"
#include "pbdvr/nurbs/basis_loop.h"
#include "pbdvr/nurbs/fit_internal.h"

namespace pbdvr::nurbs {

Curve::Curve(int degree, std::vector<double> knots, Points control_points,
             std::vector<double> weights)
    : degree_(degree),
      knots_(std::move(knots)),
      points_(std::move(control_points)),
      weights_(std::move(weights)) {
  const int p = degree_;
  const int count = static_cast<int>(points_.size());
  if (p < 1) Fail("NURBS curve: degree {} must be at least 1", p);
  if (count < p + 1) {
    Fail("NURBS curve: {} control points are too few for degree {} (need at least {})", count, p,
         p + 1);
  }
  if (static_cast<int>(knots_.size()) != count + p + 1) {
    Fail("NURBS curve: {} knots for {} control points of degree {} (need {})", knots_.size(), count,
         p, count + p + 1);
  }
  if (weights_.empty()) weights_.assign(count, 1.0);
  if (static_cast<int>(weights_.size()) != count) {
    Fail("NURBS curve: {} weights for {} control points", weights_.size(), count);
  }
  for (size_t i = 0; i < knots_.size(); ++i) {
    if (!std::isfinite(knots_[i])) Fail("NURBS curve: knot {} is not finite", i);
    if (i > 0 && knots_[i] < knots_[i - 1]) Fail("NURBS curve: knots decrease at index {}", i);
  }
  for (int i = 0; i < count; ++i) {
    if (!points_[i].allFinite()) Fail("NURBS curve: control point {} is not finite", i);
    if (!std::isfinite(weights_[i]) || weights_[i] <= 0.0) {
      Fail("NURBS curve: weight {} must be positive and finite", i);
    }
  }
  for (int i = 1; i <= p; ++i) {
    if (knots_[i] != knots_[0] || knots_[count + p - i] != knots_.back()) {
      Fail("NURBS curve: knot vector is not clamped (the first and last {} knots must be equal)",
           p + 1);
    }
  }
  if (!(knots_.back() > knots_.front())) Fail("NURBS curve: empty parameter domain");
  int multiplicity = 0;
  for (int i = p + 1; i < count; ++i) {
    multiplicity = (i > p + 1 && knots_[i] == knots_[i - 1]) ? multiplicity + 1 : 1;
    if (knots_[i] <= knots_.front() || knots_[i] >= knots_.back()) {
      Fail("NURBS curve: interior knot {} (index {}) is not inside the domain", knots_[i], i);
    }
    if (multiplicity > p) {
      Fail("NURBS curve: interior knot {} has multiplicity above the degree {}", knots_[i], p);
    }
  }
}

bool Curve::is_rational() const {
  return std::any_of(weights_.begin(), weights_.end(), [](double w) { return w != 1.0; });
}

namespace {

// Stack buffers for the usual small degrees, the heap beyond (no allocation per evaluation).
class Scratch {
 public:
  explicit Scratch(size_t size) : heap_(size > kSmall ? size : 0) {}
  double* data() { return heap_.empty() ? small_ : heap_.data(); }

 private:
  static constexpr size_t kSmall = 512;
  double small_[kSmall];
  std::vector<double> heap_;
};

}  // namespace

Point Curve::Evaluate(double u) const {
  u = std::clamp(u, u_min(), u_max());
  return internal::EvaluateInSpan(*this, u, FindSpan(degree_, knots_, num_control_points(), u));
}

int internal::FindSpanFrom(int degree, const std::vector<double>& knots, int num_control_points,
                           double u, int hint) {
  const int n = num_control_points - 1;
  // Strictly inside the domain the span is the one index with knots[i] <= u < knots[i + 1],
  // whichever way it is found; the ends and a far hint go to FindSpan.
  if (hint < degree || hint > n || !(u > knots[degree]) || !(u < knots[n + 1])) {
    return FindSpan(degree, knots, num_control_points, u);
  }
  for (int step = 0; step < 8; ++step) {
    if (u < knots[hint]) {
      --hint;
    } else if (knots[hint + 1] <= u) {
      ++hint;
    } else {
      return hint;
    }
  }
  return FindSpan(degree, knots, num_control_points, u);
}

Point internal::EvaluateNear(const Curve& curve, double u, int* span) {
  u = std::clamp(u, curve.u_min(), curve.u_max());
  *span = FindSpanFrom(curve.degree(), curve.knots(), curve.num_control_points(), u, *span);
  return EvaluateInSpan(curve, u, *span);
}

namespace {

// EvaluateInSpan at run-time degree (P = 0) or compile-time P (A2.2 inlined and unrolled; the
// same operations, so the same bits); n holds 3 (degree + 1) doubles.
template <int P>
Point EvaluateInSpanLoop(const Curve& curve, double u, int span, double* n) {
  const int degree_ = P > 0 ? P : curve.degree();
  const auto& knots_ = curve.knots();
  const auto& weights_ = curve.weights();
  const auto& points_ = curve.control_points();
  internal::BasisFunctionsLoop<P>(span, u, degree_, knots_.data(), n, n + degree_ + 1,
                                  n + 2 * (degree_ + 1));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double wsum = 0.0;
  for (int j = 0; j <= degree_; ++j) {
    const int i = span - degree_ + j;
    const double nw = n[j] * weights_[i];
    sum += nw * points_[i];
    wsum += nw;
  }
  return sum / wsum;
}

// DerivativesTo after the span search, at run-time degree (P = 0) or compile-time P (A2.3
// inlined); buffer holds DerivativesBuffer(degree, order) doubles.
size_t DerivativesBuffer(int degree, int order) {
  return (order + 1) * (degree + 1) + BasisDerivativesScratch(degree) + 4 * (order + 1);
}

template <int P>
void DerivativesLoop(const Curve& curve, double u, int span, int order, Eigen::Vector3d* c,
                     double* buffer) {
  const int degree_ = P > 0 ? P : curve.degree();
  const auto& knots_ = curve.knots();
  const auto& weights_ = curve.weights();
  const auto& points_ = curve.control_points();
  const int cols = degree_ + 1;
  double* nd = buffer;
  internal::BasisDerivativesLoop<P>(span, u, degree_, order, knots_.data(), nd,
                                    nd + (order + 1) * cols);
  // Derivatives of the homogeneous curve A(u) = sum N w P and w(u) = sum N w (A4.2).
  double* w = nd + (order + 1) * cols + BasisDerivativesScratch(degree_);
  std::vector<Eigen::Vector3d> a_heap;
  Eigen::Vector3d a_small[4];
  if (order + 1 > 4) a_heap.resize(order + 1);
  Eigen::Vector3d* a = order + 1 > 4 ? a_heap.data() : a_small;
  for (int k = 0; k <= order; ++k) {
    a[k] = Eigen::Vector3d::Zero();
    w[k] = 0.0;
    for (int j = 0; j <= degree_; ++j) {
      const int i = span - degree_ + j;
      a[k] += nd[k * cols + j] * weights_[i] * points_[i];
      w[k] += nd[k * cols + j] * weights_[i];
    }
  }
  for (int k = 0; k <= order; ++k) {
    Eigen::Vector3d v = a[k];
    double binom = 1.0;  // C(k, i)
    for (int i = 1; i <= k; ++i) {
      binom = binom * (k - i + 1) / i;
      v -= binom * w[i] * c[k - i];
    }
    c[k] = v / w[0];
  }
}

}  // namespace

Point internal::EvaluateInSpan(const Curve& curve, double u, int span) {
  switch (curve.degree()) {
    case 1: {
      double n[6];
      return EvaluateInSpanLoop<1>(curve, u, span, n);
    }
    case 2: {
      double n[9];
      return EvaluateInSpanLoop<2>(curve, u, span, n);
    }
    case 3: {
      double n[12];
      return EvaluateInSpanLoop<3>(curve, u, span, n);
    }
    default: {
      Scratch buffer(3 * (curve.degree() + 1));
      return EvaluateInSpanLoop<0>(curve, u, span, buffer.data());
    }
  }
}

std::vector<Eigen::Vector3d> Curve::Derivatives(double u, int order) const {
  std::vector<Eigen::Vector3d> c(order + 1);
  internal::DerivativesTo(*this, u, order, c.data());
  return c;
}

void internal::DerivativesTo(const Curve& curve, double u, int order, Eigen::Vector3d* c,
                             int* span_hint) {
  const int degree_ = curve.degree();
  const auto& knots_ = curve.knots();
  u = std::clamp(u, curve.u_min(), curve.u_max());
  const int span =
      span_hint
          ? (*span_hint = FindSpanFrom(degree_, knots_, curve.num_control_points(), u, *span_hint))
          : FindSpan(degree_, knots_, curve.num_control_points(), u);
  // The projections' case (degree <= 3, order <= 2) on the stack, at compile-time degree.
  double small[64];
  if (order <= 2 && DerivativesBuffer(degree_, order) <= sizeof(small) / sizeof(double)) {
    switch (degree_) {
      case 1:
        return DerivativesLoop<1>(curve, u, span, order, c, small);
      case 2:
        return DerivativesLoop<2>(curve, u, span, order, c, small);
      case 3:
        return DerivativesLoop<3>(curve, u, span, order, c, small);
      default:
        break;
    }
  }
  Scratch buffer(DerivativesBuffer(degree_, order));
  DerivativesLoop<0>(curve, u, span, order, c, buffer.data());
}

double Curve::Curvature(double u) const {
  const auto d = Derivatives(u, 2);
  const double speed = d[1].norm();
  if (speed < 1e-300) return 0.0;
  return d[1].cross(d[2]).norm() / (speed * speed * speed);
}

std::pair<double, double> Curve::InfluenceInterval(int index) const {
  if (index < 0 || index >= num_control_points()) {
    Fail("control point index {} is out of range (the curve has {})", index, num_control_points());
  }
  return {knots_[index], knots_[index + degree_ + 1]};
}

void Curve::MoveControlPoint(int index, const Eigen::Vector3d& delta) {
  InfluenceInterval(index);  // range check
  if (!delta.allFinite()) Fail("control point move is not finite");
  points_[index] += delta;
}

void Curve::SetControlPoint(int index, const Point& position) {
  InfluenceInterval(index);
  if (!position.allFinite()) Fail("control point position is not finite");
  points_[index] = position;
}

Curve Curve::Transformed(const Eigen::Isometry3d& a_from_b) const {
  Curve out = *this;
  for (auto& p : out.points_) p = a_from_b * p;
  return out;
}

Curve Curve::Reversed() const {
  std::vector<double> knots(knots_.size());
  const double sum = u_min() + u_max();
  for (size_t i = 0; i < knots_.size(); ++i) knots[i] = sum - knots_[knots_.size() - 1 - i];
  Points pts(points_.rbegin(), points_.rend());
  std::vector<double> w(weights_.rbegin(), weights_.rend());
  return Curve(degree_, std::move(knots), std::move(pts), std::move(w));
}

std::vector<std::pair<double, int>> InteriorKnots(const Curve& curve) {
  std::vector<std::pair<double, int>> out;
  const auto& u = curve.knots();
  const int p = curve.degree();
  for (int i = p + 1; i < curve.num_control_points(); ++i) {
    if (!out.empty() && out.back().first == u[i]) {
      ++out.back().second;
    } else {
      out.emplace_back(u[i], 1);
    }
  }
  return out;
}

}  // namespace pbdvr::nurbs
