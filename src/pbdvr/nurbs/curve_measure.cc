// Geometric measures of a curve: closest point, arc length, curvature.

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "pbdvr/core/error.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/nurbs/basis.h"
#include "pbdvr/nurbs/curve.h"
#include "pbdvr/nurbs/curve_distances.h"
#include "pbdvr/nurbs/curve_sampling.h"
#include "pbdvr/nurbs/fit_internal.h"

namespace pbdvr::nurbs {

std::vector<double> EvenParameters(const Curve& curve, int count) {
  if (count < 2) Fail("{} evenly spaced parameters: need at least 2", count);
  const double a = curve.u_min(), b = curve.u_max();
  std::vector<double> us;
  us.reserve(static_cast<size_t>(count));
  for (int i = 0; i + 1 < count; ++i) us.push_back(a + (b - a) * i / (count - 1));
  us.push_back(b);
  return us;
}

namespace {

// 8-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr std::array<double, 8> kGaussX = {
    -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
    0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> kGaussW = {
    0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
    0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
constexpr int kPiecesPerSpan = 8;

// Distinct knot values: the breakpoints between polynomial (rational) pieces.
std::vector<double> Breaks(const Curve& c) {
  std::vector<double> b(c.knots().begin(), c.knots().end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

template <class F>
double Integrate(double a, double b, F&& f) {
  const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
  double sum = 0.0;
  for (int i = 0; i < 8; ++i) sum += kGaussW[i] * f(mid + half * kGaussX[i]);
  return sum * half;
}

// Integral of f over [u0, u1], split at the knots and into kPiecesPerSpan pieces per span.
template <class F>
double IntegrateOverSpans(const Curve& c, double u0, double u1, F&& f) {
  const auto breaks = Breaks(c);
  double total = 0.0;
  for (size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double a = std::max(u0, breaks[k]), b = std::min(u1, breaks[k + 1]);
    if (!(b > a)) continue;
    const double h = (breaks[k + 1] - breaks[k]) / kPiecesPerSpan;
    for (double x = a; x < b;) {
      const double next = std::min(b, x + h);
      total += Integrate(x, next, f);
      if (next <= x) break;
      x = next;
    }
  }
  return total;
}

}  // namespace

namespace {

// The coarse-search samples of ClosestParameter: they do not depend on the query point, so a
// batch of queries evaluates them once.
struct CoarseSamples {
  std::vector<double> u;
  Points p;
};

CoarseSamples CoarseSearchSamples(const Curve& c) {
  const auto breaks = Breaks(c);
  const int per_span = std::max(8, 4 * c.degree());
  CoarseSamples s;
  for (size_t k = 0; k + 1 < breaks.size(); ++k) {
    for (int i = 0; i <= per_span; ++i) {
      const double u = breaks[k] + (breaks[k + 1] - breaks[k]) * i / per_span;
      s.u.push_back(u);
      s.p.push_back(c.Evaluate(u));
    }
  }
  return s;
}

double ClosestParameterFrom(const Curve& curve, const CoarseSamples& samples, const Point& q,
                            double* distance) {
  // The three nearest samples, as (squared distance, u) in increasing order: the same three a
  // sort of all of them would give, without building and sorting a list per query.
  using Candidate = std::pair<double, double>;
  std::array<Candidate, 3> candidates;
  size_t keep = 0;
  for (size_t i = 0; i < samples.u.size(); ++i) {
    const Candidate c((samples.p[i] - q).squaredNorm(), samples.u[i]);
    if (keep == candidates.size() && !(c < candidates.back())) continue;
    size_t at = std::min(keep, candidates.size() - 1);
    for (; at > 0 && c < candidates[at - 1]; --at) candidates[at] = candidates[at - 1];
    candidates[at] = c;
    keep = std::min(keep + 1, candidates.size());
  }
  const double u_min = curve.u_min(), u_max = curve.u_max();
  double best_u = candidates[0].second, best_d2 = candidates[0].first;
  for (size_t c = 0; c < keep; ++c) {
    double u = candidates[c].second;
    int span = -1;
    for (int it = 0; it < 30; ++it) {
      Eigen::Vector3d d[3];  // Curve::Derivatives(u, 2) without allocating
      internal::DerivativesTo(curve, u, 2, d, &span);
      const Eigen::Vector3d diff = d[0] - q;
      const double f = d[1].dot(diff);
      const double fp = d[2].dot(diff) + d[1].squaredNorm();
      if (std::abs(fp) < 1e-300) break;
      double next = std::clamp(u - f / fp, u_min, u_max);
      const double step = std::abs(next - u);
      u = next;
      if (step < 1e-14 * (u_max - u_min)) break;
    }
    const double d2 = (curve.Evaluate(u) - q).squaredNorm();
    if (d2 < best_d2) best_d2 = d2, best_u = u;
  }
  if (distance) *distance = std::sqrt(best_d2);
  return best_u;
}

}  // namespace

double Curve::ClosestParameter(const Point& q, double* distance) const {
  // Coarse search over every span, then Newton on f(u) = C'(u).(C(u) - q) (P&T 6.1).
  return ClosestParameterFrom(*this, CoarseSearchSamples(*this), q, distance);
}

double Curve::DistanceTo(const Point& q) const {
  double d = 0.0;
  ClosestParameter(q, &d);
  return d;
}

std::vector<double> DistancesTo(const Curve& curve, const Points& qs) {
  std::vector<double> out(qs.size());
  if (qs.empty()) return out;
  const CoarseSamples samples = CoarseSearchSamples(curve);
  // Each query on its own (the same bits as DistanceTo), chunks of them over the cores.
  constexpr size_t kChunk = 64;
  ParallelFor((qs.size() + kChunk - 1) / kChunk, [&](size_t chunk) {
    for (size_t i = chunk * kChunk; i < std::min(qs.size(), (chunk + 1) * kChunk); ++i) {
      ClosestParameterFrom(curve, samples, qs[i], &out[i]);
    }
  });
  return out;
}

double Curve::ArcLength(double u0, double u1) const {
  if (u1 < u0) return -ArcLength(u1, u0);
  return IntegrateOverSpans(*this, u0, u1,
                            [this](double u) { return Derivatives(u, 1)[1].norm(); });
}

namespace {

// 3-point Gauss-Legendre on [-1, 1], for the short steps of the Newton iterations below: exact
// to degree 5, so to round-off on intervals that short.
constexpr std::array<double, 3> kGauss3X = {-0.7745966692414834, 0.0, 0.7745966692414834};
constexpr std::array<double, 3> kGauss3W = {0.5555555555555556, 0.8888888888888888,
                                            0.5555555555555556};

// |C'(u)| for the thousands of evaluations of an arc-length table: on each span the
// homogeneous curve A(u) = sum N w P and the weight w(u) = sum N w are polynomials of the
// degree, held as Taylor coefficients at the span's start (A2.3 once per span), so that an
// evaluation is two Horner sums instead of A2.3 (the table and Newton of ch4-exp4's three
// trajectories: 44M instructions with A2.3, 9M). C' = (A' w - A w') / w^2.
class SpeedOnSpans {
 public:
  explicit SpeedOnSpans(const Curve& c) : c_(c), p_(c.degree()) {
    const auto& knots = c.knots();
    coefficients_.resize(knots.size() * (p_ + 1), Eigen::Vector4d::Zero());
    for (int s = p_; s < c.num_control_points(); ++s) {
      if (!(knots[s + 1] > knots[s])) continue;
      const Eigen::MatrixXd nd = BasisDerivatives(s, knots[s], p_, p_, knots);
      double factorial = 1.0;
      for (int k = 0; k <= p_; ++k) {
        if (k > 0) factorial *= k;
        Eigen::Vector4d sum = Eigen::Vector4d::Zero();
        for (int j = 0; j <= p_; ++j) {
          const int i = s - p_ + j;
          const double nw = nd(k, j) * c.weights()[i];
          sum.head<3>() += nw * c.control_points()[i];
          sum(3) += nw;
        }
        coefficients_[s * (p_ + 1) + k] = sum / factorial;
      }
    }
  }
  double operator()(double u) {
    const auto& knots = c_.knots();
    u = std::clamp(u, c_.u_min(), c_.u_max());
    span_ = internal::FindSpanFrom(p_, knots, c_.num_control_points(), u, span_);
    const double t = u - knots[span_];
    const Eigen::Vector4d* a = &coefficients_[span_ * (p_ + 1)];
    Eigen::Vector4d value = a[p_], slope = Eigen::Vector4d::Zero();
    for (int k = p_ - 1; k >= 0; --k) {
      slope = slope * t + value;
      value = value * t + a[k];
    }
    const double w = value(3);
    return (slope.head<3>() * w - value.head<3>() * slope(3)).norm() / (w * w);
  }

 private:
  const Curve& c_;
  int p_;
  std::vector<Eigen::Vector4d> coefficients_;  // (p + 1) per span, by span index
  int span_ = -1;
};

// Cumulative arc length on a grid of cells, u[0] = u_min, s[0] = 0, s.back() = the length:
// kPiecesPerSpan pieces per span, each halved until 8-point Gauss-Legendre on the halves agrees
// with it on the whole to 1e-14 (near a cusp |C'| is not smooth enough for one rule).
struct ArcLengthGrid {
  std::vector<double> u, s;
};

void AppendCells(SpeedOnSpans& speed, double a, double b, double whole, int depth,
                 ArcLengthGrid* g) {
  const double mid = 0.5 * (a + b);
  const double left = Integrate(a, mid, speed), right = Integrate(mid, b, speed);
  if (depth < 16 && std::abs(left + right - whole) > 1e-14 * (left + right)) {
    AppendCells(speed, a, mid, left, depth + 1, g);
    AppendCells(speed, mid, b, right, depth + 1, g);
    return;
  }
  g->u.push_back(mid);
  g->s.push_back(g->s.back() + left);
  g->u.push_back(b);
  g->s.push_back(g->s.back() + right);
}

ArcLengthGrid MakeArcLengthGrid(const Curve& c, SpeedOnSpans& speed) {
  const auto breaks = Breaks(c);
  ArcLengthGrid g;
  g.u.push_back(c.u_min());
  g.s.push_back(0.0);
  for (size_t k = 0; k + 1 < breaks.size(); ++k) {
    for (int i = 1; i <= kPiecesPerSpan; ++i) {
      const double a = g.u.back();
      const double b = breaks[k] + (breaks[k + 1] - breaks[k]) * i / kPiecesPerSpan;
      AppendCells(speed, a, b, Integrate(a, b, speed), 0, &g);
    }
  }
  return g;
}

// Newton on s(u) = target in the grid cell that holds it, from the linear interpolation. Each
// step's s comes from the last one plus the short piece between them (3-point rule), not from
// the cell's start again: 3 evaluations a step instead of 9. *cell moves from where the last
// target left it, so ascending targets walk the grid once.
double ParameterAt(SpeedOnSpans& speed, const ArcLengthGrid& g, double target, size_t* cell) {
  while (*cell > 0 && g.s[*cell] > target) --*cell;
  while (*cell + 2 < g.s.size() && g.s[*cell + 1] < target) ++*cell;
  const double a = g.u[*cell], b = g.u[*cell + 1];
  const double sa = g.s[*cell], sb = g.s[*cell + 1];
  double u = sb > sa ? std::clamp(a + (b - a) * (target - sa) / (sb - sa), a, b) : a;
  double s = sa + Integrate(a, u, speed);
  for (int it = 0; it < 20; ++it) {
    const double v = speed(u);
    if (v < 1e-300) break;
    const double next = std::clamp(u - (s - target) / v, a, b);
    const double half = 0.5 * (next - u), mid = 0.5 * (next + u);
    double piece = 0.0;
    for (int i = 0; i < 3; ++i) piece += kGauss3W[i] * speed(mid + half * kGauss3X[i]);
    const double step = std::abs(next - u);
    u = next;
    s += piece * half;
    if (step < 1e-15 * std::max(1.0, std::abs(u))) break;  // round-off, on any knot scale
  }
  return u;
}

}  // namespace

std::vector<double> Curve::EqualArcLengthParameters(int count) const {
  if (count < 2) Fail("equal arc-length sampling needs at least 2 samples (got {})", count);
  SpeedOnSpans speed(*this);
  const ArcLengthGrid grid = MakeArcLengthGrid(*this, speed);
  const double total = grid.s.back();
  std::vector<double> out(count);
  out.front() = u_min();
  out.back() = u_max();
  size_t cell = 0;
  for (int j = 1; j + 1 < count; ++j) {
    out[j] = ParameterAt(speed, grid, total * j / (count - 1), &cell);
  }
  return out;
}

std::vector<double> Curve::ParametersAtArcLengths(const std::vector<double>& s) const {
  SpeedOnSpans speed(*this);
  const ArcLengthGrid grid = MakeArcLengthGrid(*this, speed);
  std::vector<double> out(s.size());
  size_t cell = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    out[i] = s[i] <= 0.0 ? u_min() : ParameterAt(speed, grid, s[i], &cell);
  }
  return out;
}

double Curve::MaxCurvature() const {
  const auto breaks = Breaks(*this);
  double best = 0.0;
  for (size_t k = 0; k + 1 < breaks.size(); ++k) {
    for (int i = 0; i <= 64; ++i) {
      best = std::max(best, Curvature(breaks[k] + (breaks[k + 1] - breaks[k]) * i / 64));
    }
  }
  return best;
}

double Curve::BendingEnergy() const {
  // |d2C/ds2| = curvature, so the integral over s is the integral of k(u)^2 |C'(u)| over u.
  return IntegrateOverSpans(*this, u_min(), u_max(), [this](double u) {
    const auto d = Derivatives(u, 2);
    const double speed = d[1].norm();
    if (speed < 1e-300) return 0.0;
    const double k = d[1].cross(d[2]).norm() / (speed * speed * speed);
    return k * k * speed;
  });
}

}  // namespace pbdvr::nurbs
