// The error-bounded fit (P&T 9.4.4): the queued knot removal against the plain rescan it
// replaced (kept here as the brute-force reference), and the bound checked by dense sampling on
// noisy, sparse, closed and self-intersecting curves.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/nurbs/basis.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/nurbs/fit_internal.h"
#include "pbdvr/nurbs/knot_removal.h"
#include "test_curves.h"

namespace pbdvr::nurbs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- Reference: the O(n^3) rescan (pbdvr before the queue), through the public Curve API ----

double RefBasisValue(const Curve& curve, int index, double u) {
  const int p = curve.degree();
  const int span = FindSpan(p, curve.knots(), curve.num_control_points(), u);
  if (index < span - p || index > span) return 0.0;
  return BasisFunctions(span, u, p, curve.knots())[index - (span - p)];
}

double RefRemovalWeight(const Curve& curve, int r, int s, double u) {
  const int p = curve.degree();
  if ((p + s) % 2 == 0) return RefBasisValue(curve, r - (p + s) / 2, u);
  const int i = r - p + (p - s + 1) / 2;
  return std::min(1.0, RefBasisValue(curve, i - 1, u) + RefBasisValue(curve, i, u));
}

// Every round: the smallest bound among the knots not blocked, blocked when its error test
// fails, all unblocked after a removal.
Curve RescanRemoval(Curve curve, const std::vector<double>& params, std::vector<double>& errors,
                    double tolerance) {
  const int p = curve.degree();
  std::vector<double> blocked;
  for (;;) {
    double best_bound = kInf, best_u = 0.0;
    int best_s = 0;
    for (const auto& [u, s] : InteriorKnots(curve)) {
      if (std::find(blocked.begin(), blocked.end(), u) != blocked.end()) continue;
      const double b = curve.KnotRemovalErrorBound(u);
      if (b < best_bound) best_bound = b, best_u = u, best_s = s;
    }
    if (!std::isfinite(best_bound)) break;
    const auto& knots = curve.knots();
    const int r =
        static_cast<int>(std::upper_bound(knots.begin(), knots.end(), best_u) - knots.begin()) - 1;
    const double lo = knots[std::max(0, r - p - 1)];
    const double hi = knots[std::min<int>(static_cast<int>(knots.size()) - 1, r + p + 1)];
    const size_t k0 = std::lower_bound(params.begin(), params.end(), lo) - params.begin();
    const size_t k1 = std::upper_bound(params.begin(), params.end(), hi) - params.begin();
    std::vector<double> updated;
    bool ok = true;
    for (size_t k = k0; k < k1 && ok; ++k) {
      const double e = errors[k] + best_bound * RefRemovalWeight(curve, r, best_s, params[k]);
      ok = e <= tolerance;
      updated.push_back(e);
    }
    int removed = 0;
    Curve next = ok ? curve.RemoveKnot(best_u, 1, kInf, &removed) : curve;
    if (!ok || removed != 1) {
      blocked.push_back(best_u);
      continue;
    }
    for (size_t k = k0; k < k1; ++k) errors[k] = updated[k - k0];
    curve = std::move(next);
    blocked.clear();
  }
  return curve;
}

// ---- Data ----

// Points along a path with Gaussian noise (m); `closed` ends where it starts.
enum class Shape { kWave, kHelix, kCircle, kFigureEight, kTrefoil };

Points MakePath(Shape shape, int count, double noise, uint64_t seed) {
  Rng rng(seed);
  Points pts;
  for (int i = 0; i < count; ++i) {
    const double t = static_cast<double>(i) / (count - 1), a = 2 * M_PI * t;
    Eigen::Vector3d q;
    switch (shape) {
      case Shape::kWave:
        q = {0.5 * t, 0.2 * std::sin(6.0 * t), 0.1 * std::cos(4.0 * t)};
        break;
      case Shape::kHelix:  // 4 turns, radius 0.1 m, 0.2 m high
        q = {0.1 * std::cos(4 * a), 0.1 * std::sin(4 * a), 0.2 * t};
        break;
      case Shape::kCircle:  // closed
        q = {0.15 * std::cos(a), 0.15 * std::sin(a), 0.0};
        break;
      case Shape::kFigureEight:  // closed, crosses itself at the origin
        q = {0.2 * std::sin(a), 0.1 * std::sin(2 * a), 0.0};
        break;
      case Shape::kTrefoil:  // closed, planar projection crosses itself three times
        q = {0.1 * (std::sin(a) + 2 * std::sin(2 * a)), 0.1 * (std::cos(a) - 2 * std::cos(2 * a)),
             0.0};
        break;
    }
    if (noise > 0 && i > 0 && i + 1 < count) {
      q += rng.NormalVector3(noise);
    }
    pts.push_back(q);
  }
  return pts;
}

// Upper bound on the distance from q to the curve, independent of the fit's own Newton
// projection: samples 16 per non-empty span, then halved until neighbours are at most `spacing`
// apart (a fit may cross a short span at 100 m per unit parameter: 64 samples there were 24 mm
// apart, and the nearest one lay on another part of the curve); each local minimum of the
// sampled distance within 2 spacings of the nearest is refined by golden section between its
// neighbours. Every candidate is a point of the curve, so never below the true distance.
struct Sampled {
  std::vector<double> u;
  Points x;
};
Sampled SampleCurve(const Curve& c, double spacing) {
  Sampled s;
  const auto& k = c.knots();
  for (size_t i = 0; i + 1 < k.size(); ++i) {
    if (!(k[i + 1] > k[i])) continue;
    for (int j = 0; j < 16; ++j) s.u.push_back(k[i] + (k[i + 1] - k[i]) * j / 16.0);
  }
  s.u.push_back(c.u_max());
  for (double u : s.u) s.x.push_back(c.Evaluate(u));
  for (int round = 0; round < 30; ++round) {
    Sampled finer;
    for (size_t i = 0; i < s.u.size(); ++i) {
      finer.u.push_back(s.u[i]), finer.x.push_back(s.x[i]);
      if (i + 1 == s.u.size() || (s.x[i + 1] - s.x[i]).norm() <= spacing) continue;
      const double mid = 0.5 * (s.u[i] + s.u[i + 1]);
      finer.u.push_back(mid), finer.x.push_back(c.Evaluate(mid));
    }
    const bool done = finer.u.size() == s.u.size();
    s = std::move(finer);
    if (done) break;
  }
  return s;
}

double GoldenSection(const Curve& c, const Point& q, double lo, double hi) {
  for (int it = 0; it < 80; ++it) {
    const double a = lo + (hi - lo) * 0.381966, b = lo + (hi - lo) * 0.618034;
    if ((c.Evaluate(a) - q).norm() < (c.Evaluate(b) - q).norm()) {
      hi = b;
    } else {
      lo = a;
    }
  }
  return (c.Evaluate(0.5 * (lo + hi)) - q).norm();
}

double SampledDistance(const Curve& c, const Sampled& s, const Point& q, double spacing) {
  const size_t n = s.x.size();
  double nearest2 = kInf;
  std::vector<std::pair<double, size_t>> minima;  // (squared distance, sample)
  // Squared distances of samples i - 1, i, i + 1 (the ends count as their own neighbours).
  double prev = (s.x[0] - q).squaredNorm(), here = prev;
  for (size_t i = 0; i < n; ++i) {
    const double next = i + 1 < n ? (s.x[i + 1] - q).squaredNorm() : here;
    nearest2 = std::min(nearest2, here);
    if (here <= prev && here <= next) minima.emplace_back(here, i);
    prev = here, here = next;
  }
  const double nearest = std::sqrt(nearest2), reach = nearest + 2 * spacing;
  double best = nearest;
  for (const auto& [d2, i] : minima) {
    if (d2 > reach * reach) continue;
    best = std::min(best, GoldenSection(c, q, s.u[i > 0 ? i - 1 : 0], s.u[std::min(i + 1, n - 1)]));
  }
  return best;
}

void ExpectSameCurve(const Curve& a, const Curve& b) {
  ASSERT_EQ(a.degree(), b.degree());
  ASSERT_EQ(a.knots(), b.knots());
  ASSERT_EQ(a.num_control_points(), b.num_control_points());
  for (int i = 0; i < a.num_control_points(); ++i) {
    ASSERT_EQ(a.control_points()[i], b.control_points()[i]) << "control point " << i;
  }
}

// ---- The queue gives exactly the rescan's curve ----

// The fit's first step: the polyline through the data, degree 1.
TEST(KnotRemoval, SameAsRescanFromThePolyline) {
  for (Shape shape : {Shape::kWave, Shape::kHelix, Shape::kFigureEight}) {
    for (double tol : {0.001, 0.004, 0.02}) {
      const Points pts = MakePath(shape, 200, 0.002, 7);
      const std::vector<double> u = ParameterizePoints(pts, Parameterization::kChord);
      std::vector<double> knots = {0.0, 0.0};
      knots.insert(knots.end(), u.begin() + 1, u.end() - 1);
      knots.insert(knots.end(), {1.0, 1.0});
      const Curve polyline(1, knots, pts);
      std::vector<double> e_fast(pts.size(), 0.0), e_ref(pts.size(), 0.0);
      const Curve fast = internal::RemoveKnotsWithinBound(polyline, u, e_fast, tol);
      const Curve ref = RescanRemoval(polyline, u, e_ref, tol);
      ExpectSameCurve(fast, ref);
      EXPECT_EQ(e_fast, e_ref);
      EXPECT_LT(fast.num_control_points(), polyline.num_control_points());
      for (double e : e_fast) EXPECT_LE(e, tol);
    }
  }
}

// Higher degrees, uneven and multiple interior knots, starting errors already spent.
TEST(KnotRemoval, SameAsRescanOnCubicsWithMultipleKnots) {
  for (int p : {2, 3, 4}) {
    for (uint64_t seed : {1, 2, 3}) {
      const Curve base = testing::RandomCurve(p, 40, seed);
      // Doubled knots (one in three) and a degree-raised copy (all knots of multiplicity 2).
      Curve doubled = base;
      const auto interior = InteriorKnots(base);
      for (size_t j = 0; j < interior.size(); j += 3)
        doubled = doubled.InsertKnot(interior[j].first);
      for (const Curve& c : {base, doubled, base.ElevateDegree(1)}) {
        Rng rng(seed);
        std::vector<double> u;
        for (int k = 0; k < 400; ++k) u.push_back(rng.Uniform(0, 1));
        u.push_back(0.0), u.push_back(1.0);
        std::sort(u.begin(), u.end());
        std::vector<double> e_fast(u.size()), e_ref;
        for (double& e : e_fast) e = rng.Uniform(0.0, 0.02);
        e_ref = e_fast;
        const Curve fast = internal::RemoveKnotsWithinBound(c, u, e_fast, 0.05);
        const Curve ref = RescanRemoval(c, u, e_ref, 0.05);
        ExpectSameCurve(fast, ref);
        EXPECT_EQ(e_fast, e_ref);
      }
    }
  }
}

// Several demonstrations: groups of points share one parameter.
TEST(KnotRemoval, SameAsRescanWithRepeatedParameters) {
  const Points line = MakePath(Shape::kWave, 60, 0.0, 1);
  std::vector<double> u = ParameterizePoints(line, Parameterization::kChord);
  std::vector<double> knots = {0.0, 0.0};
  knots.insert(knots.end(), u.begin() + 1, u.end() - 1);
  knots.insert(knots.end(), {1.0, 1.0});
  const Curve polyline(1, knots, line);
  std::vector<double> params;
  for (double v : u) params.insert(params.end(), 3, v);
  std::vector<double> e_fast(params.size(), 0.003), e_ref = e_fast;
  const Curve fast = internal::RemoveKnotsWithinBound(polyline, params, e_fast, 0.01);
  const Curve ref = RescanRemoval(polyline, params, e_ref, 0.01);
  ExpectSameCurve(fast, ref);
  EXPECT_EQ(e_fast, e_ref);
  EXPECT_LT(fast.num_control_points(), polyline.num_control_points());
}

// The polyline (degree 1) through pts at parameters u, its interior knots the inner u.
Curve PolylineAt(const Points& pts, const std::vector<double>& u) {
  std::vector<double> knots = {u.front(), u.front()};
  knots.insert(knots.end(), u.begin() + 1, u.end() - 1);
  knots.insert(knots.end(), {u.back(), u.back()});
  return Curve(1, knots, pts);
}

// Fast and rescan removal from `c` give one curve and the same errors, all within tol.
void ExpectRemovalAsRescan(const Curve& c, const std::vector<double>& u, double tol) {
  std::vector<double> e_fast(u.size(), 0.0), e_ref = e_fast;
  const Curve fast = internal::RemoveKnotsWithinBound(c, u, e_fast, tol);
  const Curve ref = RescanRemoval(c, u, e_ref, tol);
  ExpectSameCurve(fast, ref);
  EXPECT_EQ(e_fast, e_ref);
  for (double e : e_fast) EXPECT_LE(e, tol);
}

// Degenerate inputs: no interior knot at all (the queue starts empty: a straight segment's
// second pass, after its first removed every knot, crashed the heap's build), one to three
// knots, every knot removable, repeated points and a closed polyline.
TEST(KnotRemoval, SameAsRescanOnDegenerateInputs) {
  for (int p : {1, 2, 3}) {  // Bezier curves: nothing to remove, the curve comes back as is
    const Curve bezier = testing::RandomCurve(p, p + 1, 5);
    SCOPED_TRACE(::testing::Message() << "Bezier p=" << p);
    ExpectRemovalAsRescan(bezier, {0.0, 0.3, 1.0}, 0.01);
    ExpectRemovalAsRescan(bezier, {0.0, 1.0}, 0.0);
  }
  for (int count : {2, 3, 4, 5}) {  // a straight segment: every interior knot removable
    Points pts;
    for (int i = 0; i < count; ++i) pts.push_back({0.1 * i, 0.05 * i, -0.02 * i});
    const std::vector<double> u = ParameterizePoints(pts, Parameterization::kChord);
    SCOPED_TRACE(::testing::Message() << "segment of " << count << " points");
    const Curve line = PolylineAt(pts, u);
    for (double tol : {0.0, 1e-9, 0.01}) ExpectRemovalAsRescan(line, u, tol);
    std::vector<double> e(u.size(), 0.0);
    EXPECT_EQ(internal::RemoveKnotsWithinBound(line, u, e, 1e-9).num_control_points(), 2);
  }
  {  // repeated points: knots of multiplicity 2 and zero-length spans (uniform parameters)
    const Points pts = {{0, 0, 0},     {0.1, 0, 0},   {0.1, 0, 0},
                        {0.2, 0.1, 0}, {0.2, 0.1, 0}, {0.3, 0, 0}};
    const std::vector<double> u = ParameterizePoints(pts, Parameterization::kUniform);
    SCOPED_TRACE("repeated points");
    for (double tol : {0.0, 0.01, 0.1}) ExpectRemovalAsRescan(PolylineAt(pts, u), u, tol);
  }
  {  // closed: the polyline ends where it starts
    Points pts = MakePath(Shape::kCircle, 9, 0.0, 1);
    const std::vector<double> u = ParameterizePoints(pts, Parameterization::kChord);
    SCOPED_TRACE("closed");
    for (double tol : {0.0, 0.01, 1.0}) ExpectRemovalAsRescan(PolylineAt(pts, u), u, tol);
  }
}

// The case that crashed: the whole fit of a straight segment at degrees above 1, from 2 to 4
// points and from a dense sampling.
TEST(ErrorBoundShapes, StraightSegmentAtEveryDegree) {
  for (int count : {2, 3, 4, 50}) {
    Points pts;
    for (int i = 0; i < count; ++i)
      pts.push_back({0.2 * i / (count - 1), 0.1, 0.3 * i / (count - 1)});
    for (int p : {1, 2, 3, 5}) {
      ErrorBoundOptions o;
      o.degree = p;
      o.tolerance_m = 0.001;
      const FitResult r = FitWithinErrorBound(o, pts);
      SCOPED_TRACE(::testing::Message() << count << " points, p=" << p);
      ASSERT_EQ(r.status, FitStatus::kOk) << r.message;
      EXPECT_EQ(r.curve.degree(), p);
      EXPECT_EQ(r.num_control_points, p + 1);  // one Bezier segment
      EXPECT_LE(r.max_error_m, o.tolerance_m);
    }
  }
}

// ---- The bound holds on hard shapes ----

struct Case {
  const char* name;
  Shape shape;
  int count;
  double noise_m, tolerance_m;
};

// The reference itself: q on a long fast span, between two of its first 64 samples (15.6 mm from
// each), while another span passes 10 mm away; the distance is 0, not those 10 mm (what the
// clang build's circle fit at p = 5 met, 3.46 mm reported for a point the curve passes through).
TEST(ErrorBoundShapes, DenseSamplingFindsThePointOnAFastSpan) {
  const Points ctrl = {{-1, 0, 0}, {1, 0, 0}, {0.015625, 0.01, -0.001}, {0.015625, 0.01, 0.001}};
  const Curve curve(1, {0, 0, 0.5, 0.9, 1, 1}, ctrl);
  const Point q(0.015625, 0, 0);
  const double spacing = 1e-3;
  EXPECT_LT(SampledDistance(curve, SampleCurve(curve, spacing), q, spacing), 1e-9);
}

TEST(ErrorBoundShapes, EveryPointWithinTheToleranceByDenseSampling) {
  const Case cases[] = {
      {"noisy wave", Shape::kWave, 300, 0.004, 0.005},
      {"noisy helix", Shape::kHelix, 300, 0.002, 0.003},
      {"sparse wave", Shape::kWave, 9, 0.0, 1e-4},
      {"sparse helix", Shape::kHelix, 14, 0.001, 5e-4},
      {"closed circle", Shape::kCircle, 200, 0.001, 0.002},
      {"figure eight", Shape::kFigureEight, 300, 0.001, 0.002},
      {"trefoil", Shape::kTrefoil, 300, 0.002, 0.004},
      {"exact trefoil", Shape::kTrefoil, 200, 0.0, 1e-4},
  };
  for (const Case& c : cases) {
    for (int p : {1, 3, 5}) {
      const Points pts = MakePath(c.shape, c.count, c.noise_m, 11);
      ErrorBoundOptions o;
      o.degree = p;
      o.tolerance_m = c.tolerance_m;
      const FitResult r = FitWithinErrorBound(o, pts);
      SCOPED_TRACE(::testing::Message() << c.name << " p=" << p);
      ASSERT_EQ(r.status, FitStatus::kOk) << r.message;
      EXPECT_EQ(r.curve.degree(), p);
      EXPECT_LE(r.max_error_m, c.tolerance_m);
      // At worst (E below the data's scatter) the polyline through the data raised to degree p.
      EXPECT_LE(r.num_control_points, (c.count - 1) * p + 1);
      const double spacing = c.tolerance_m;
      const Sampled s = SampleCurve(r.curve, spacing);
      double worst = 0.0;
      for (const auto& q : pts) worst = std::max(worst, SampledDistance(r.curve, s, q, spacing));
      EXPECT_LE(worst, c.tolerance_m * (1 + 1e-9));
      EXPECT_EQ(r.curve.Evaluate(0), pts.front());
      EXPECT_LT((r.curve.Evaluate(1) - pts.back()).norm(), 1e-12);
    }
  }
}

}  // namespace
}  // namespace pbdvr::nurbs
