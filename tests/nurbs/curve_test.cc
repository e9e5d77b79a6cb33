// The curve library against analytic references (circles, finite differences, brute force).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/nurbs/basis.h"
#include "pbdvr/nurbs/curve.h"
#include "pbdvr/nurbs/curve_distances.h"
#include "pbdvr/nurbs/curve_sampling.h"
#include "test_curves.h"

namespace pbdvr::nurbs {
namespace {

using testing::FullCircle;
using testing::QuarterCircle;
using testing::RandomCurve;

double MaxDifference(const Curve& a, const Curve& b, int samples = 997) {
  double worst = 0.0;
  for (int i = 0; i <= samples; ++i) {
    const double u = static_cast<double>(i) / samples;
    worst = std::max(worst, (a.Evaluate(u) - b.Evaluate(u)).norm());
  }
  return worst;
}

// The Cox-de Boor recursion of eq. 4.8 written directly: an independent reference.
double CoxDeBoor(int i, int p, double u, const std::vector<double>& U) {
  if (p == 0) {
    const bool last = u == U.back() && U[i + 1] == U.back() && U[i] < U[i + 1];
    return (U[i] <= u && u < U[i + 1]) || last ? 1.0 : 0.0;
  }
  double a = 0.0, b = 0.0;
  if (U[i + p] > U[i]) a = (u - U[i]) / (U[i + p] - U[i]) * CoxDeBoor(i, p - 1, u, U);
  if (U[i + p + 1] > U[i + 1]) {
    b = (U[i + p + 1] - u) / (U[i + p + 1] - U[i + 1]) * CoxDeBoor(i + 1, p - 1, u, U);
  }
  return a + b;
}

TEST(Basis, NonNegativeSumToOneAndMatchRecursion) {
  // Degrees 2-5 take the unrolled path, the others the loop.
  for (int p = 1; p <= 7; ++p) {
    const Curve c = RandomCurve(p, p + 6, 10 + p);
    const auto& U = c.knots();
    const int n = c.num_control_points();
    for (int s = 0; s <= 200; ++s) {
      const double u = s / 200.0;
      const int span = FindSpan(p, U, n, u);
      ASSERT_LE(U[span], u);
      const auto N = BasisFunctions(span, u, p, U);
      // A2.3's first row does the same operations in the same order: the same bits.
      const Eigen::MatrixXd d0 = BasisDerivatives(span, u, p, 0, U);
      double sum = 0.0;
      for (int j = 0; j <= p; ++j) {
        EXPECT_EQ(N[j], d0(0, j)) << "degree " << p << " u " << u;
        EXPECT_GE(N[j], -1e-15);
        sum += N[j];
        EXPECT_NEAR(N[j], CoxDeBoor(span - p + j, p, u, U), 1e-12);
      }
      EXPECT_NEAR(sum, 1.0, 1e-13);
    }
  }
}

TEST(Basis, DerivativesEqualFiniteDifferences) {
  const int p = 4;
  const Curve c = RandomCurve(p, 9, 3);
  const auto& U = c.knots();
  const double h = 1e-6;
  for (double u : {0.013, 0.21, 0.5, 0.77, 0.93}) {
    const int span = FindSpan(p, U, 9, u);
    if (u - h < U[span] || u + h >= U[span + 1]) continue;
    const auto d = BasisDerivatives(span, u, p, 2, U);
    const auto plus = BasisFunctions(span, u + h, p, U);
    const auto minus = BasisFunctions(span, u - h, p, U);
    const auto mid = BasisFunctions(span, u, p, U);
    for (int j = 0; j <= p; ++j) {
      EXPECT_NEAR(d(0, j), mid[j], 1e-14);
      EXPECT_NEAR(d(1, j), (plus[j] - minus[j]) / (2 * h), 1e-5);
      EXPECT_NEAR(d(2, j), (plus[j] - 2 * mid[j] + minus[j]) / (h * h), 2e-2);
    }
  }
}

TEST(Curve, EvenParametersSpanTheDomainExactly) {
  const Curve c(1, {0.1, 0.1, 0.7, 0.7}, {{0, 0, 0}, {1, 0, 0}});
  const std::vector<double> us = EvenParameters(c, 7);
  ASSERT_EQ(us.size(), 7u);
  EXPECT_EQ(us.front(), 0.1);
  EXPECT_EQ(us.back(), 0.7);  // exactly the end, never rounded past it
  for (size_t i = 1; i < us.size(); ++i) EXPECT_NEAR(us[i] - us[i - 1], 0.1, 1e-15);
  EXPECT_EQ(EvenParameters(c, 2), (std::vector<double>{0.1, 0.7}));
  EXPECT_THROW(EvenParameters(c, 1), Error);
}

TEST(Curve, RationalCircleIsExact) {
  const Curve c = FullCircle(2.0);
  for (int i = 0; i <= 100; ++i) {
    const double u = i / 100.0;
    EXPECT_NEAR(c.Evaluate(u).norm(), 2.0, 1e-13);
    EXPECT_NEAR(c.Curvature(u), 0.5, 1e-10);
  }
  EXPECT_NEAR(c.Length(), 4.0 * std::numbers::pi, 1e-9);
  EXPECT_NEAR(QuarterCircle(1.0).Length(), std::numbers::pi / 2, 1e-11);
  EXPECT_NEAR(c.MaxCurvature(), 0.5, 1e-9);
  EXPECT_NEAR(c.BendingEnergy(), 0.25 * 4.0 * std::numbers::pi, 1e-8);  // k^2 L
}

TEST(Curve, DerivativesEqualFiniteDifferences) {
  for (bool rational : {false, true}) {
    const Curve c = RandomCurve(3, 8, 7, rational);
    const double h = 1e-5;
    for (double u : {0.1, 0.33, 0.61, 0.87}) {
      const auto d = c.Derivatives(u, 3);
      EXPECT_LT((d[0] - c.Evaluate(u)).norm(), 1e-14);
      const Eigen::Vector3d fd1 = (c.Evaluate(u + h) - c.Evaluate(u - h)) / (2 * h);
      const Eigen::Vector3d fd2 =
          (c.Evaluate(u + h) - 2 * c.Evaluate(u) + c.Evaluate(u - h)) / (h * h);
      EXPECT_LT((d[1] - fd1).norm(), 1e-5 * (1 + d[1].norm())) << u;
      EXPECT_LT((d[2] - fd2).norm(), 1e-2 * (1 + d[2].norm())) << u;
      const auto dp = c.Derivatives(u + h, 2), dm = c.Derivatives(u - h, 2);
      EXPECT_LT((d[3] - (dp[2] - dm[2]) / (2 * h)).norm(), 1e-3 * (1 + d[3].norm())) << u;
    }
  }
}

TEST(Curve, KnotInsertionLeavesCurveUnchanged) {
  for (bool rational : {false, true}) {
    const Curve c = RandomCurve(3, 7, 21, rational);
    Curve d = c.InsertKnot(0.4321, 2).InsertKnot(0.9, 1);
    EXPECT_EQ(d.num_control_points(), 10);
    EXPECT_LT(MaxDifference(c, d), 1e-13);
    // Inserting an existing knot up to multiplicity p (capped there).
    const double k = c.knots()[4];
    Curve e = c.InsertKnot(k, 5);
    EXPECT_EQ(e.num_control_points(), 9);
    EXPECT_LT(MaxDifference(c, e), 1e-13);
  }
  EXPECT_THROW(RandomCurve(3, 7, 21).InsertKnot(1.0), Error);
}

TEST(Curve, KnotRemovalUndoesInsertionAndRespectsTolerance) {
  const Curve c = RandomCurve(3, 7, 5);
  const Curve d = c.InsertKnot(0.37, 2);
  int removed = 0;
  const Curve e = d.RemoveKnot(0.37, 2, 1e-9, &removed);
  EXPECT_EQ(removed, 2);
  ASSERT_EQ(e.num_control_points(), c.num_control_points());
  for (int i = 0; i < c.num_control_points(); ++i) {
    EXPECT_LT((e.control_points()[i] - c.control_points()[i]).norm(), 1e-10);
  }
  EXPECT_LT(d.KnotRemovalErrorBound(0.37), 1e-10);
  // A knot the curve needs: the bound is large, and removal within a small tolerance refuses.
  const double k = c.knots()[4];
  const double bound = c.KnotRemovalErrorBound(k);
  EXPECT_GT(bound, 1e-3);
  c.RemoveKnot(k, 1, bound * 0.5, &removed);
  EXPECT_EQ(removed, 0);
  // With a tolerance above the bound the knot goes and the curve moves by at most the bound.
  const Curve f = c.RemoveKnot(k, 1, bound * 1.0001, &removed);
  EXPECT_EQ(removed, 1);
  EXPECT_LE(MaxDifference(c, f, 4000), bound * 1.0001);
  // Rational curves: the inserted knot of a circle comes out again.
  const Curve circle = FullCircle(1.0).InsertKnot(0.1);
  const Curve back = circle.RemoveKnot(0.1, 1, 1e-9, &removed);
  EXPECT_EQ(removed, 1);
  EXPECT_LT(MaxDifference(back, FullCircle(1.0)), 1e-12);
}

TEST(Curve, DegreeElevationLeavesCurveUnchanged) {
  for (bool rational : {false, true}) {
    for (int p = 1; p <= 4; ++p) {
      const Curve c = RandomCurve(p, p + 4, 40 + p, rational);
      for (int t = 1; t <= 2; ++t) {
        const Curve e = c.ElevateDegree(t);
        EXPECT_EQ(e.degree(), p + t);
        // Each distinct interior knot gains multiplicity t (P&T 5.5).
        const int interior = static_cast<int>(InteriorKnots(c).size());
        EXPECT_EQ(e.num_control_points(), c.num_control_points() + t * (interior + 1));
        EXPECT_LT(MaxDifference(c, e), 1e-12) << "p=" << p << " t=" << t;
      }
    }
  }
  const Curve circle = FullCircle(3.0).ElevateDegree(1);
  for (int i = 0; i <= 50; ++i) EXPECT_NEAR(circle.Evaluate(i / 50.0).norm(), 3.0, 1e-12);
}

TEST(Curve, ClosestPointMatchesBruteForce) {
  const Curve c = RandomCurve(3, 9, 77);
  Rng rng(5);
  for (int t = 0; t < 20; ++t) {
    const Point q = rng.UniformVector3(-1, 1);
    double brute = 1e300;
    for (int i = 0; i <= 20000; ++i) brute = std::min(brute, (c.Evaluate(i / 20000.0) - q).norm());
    double d = 0.0;
    c.ClosestParameter(q, &d);
    EXPECT_LE(d, brute + 1e-12);
    EXPECT_GT(d, brute - 1e-5);
  }
  // On a circle the closest point to any off-centre point is along its radius.
  const Curve circle = FullCircle(1.0);
  EXPECT_NEAR(circle.DistanceTo({3, 4, 0}), 4.0, 1e-10);
  EXPECT_NEAR(circle.DistanceTo({0.3, 0.4, 0}), 0.5, 1e-10);
}

TEST(Curve, BatchDistancesEqualOneByOne) {
  const Curve c = RandomCurve(3, 9, 78);
  Rng rng(6);
  Points qs;
  for (int t = 0; t < 150; ++t) {
    const double y = rng.Uniform(-1, 1);  // y first: GCC's order of the old call arguments
    qs.emplace_back(rng.Uniform(-1, 1), y, 0.3);
  }
  const std::vector<double> batch = DistancesTo(c, qs);
  ASSERT_EQ(batch.size(), qs.size());
  for (size_t i = 0; i < qs.size(); ++i) EXPECT_EQ(batch[i], c.DistanceTo(qs[i])) << i;
  EXPECT_TRUE(DistancesTo(c, {}).empty());
}

TEST(Curve, EqualArcLengthSampling) {
  const Curve c = RandomCurve(3, 8, 8);
  const auto u = c.EqualArcLengthParameters(41);
  ASSERT_EQ(u.size(), 41u);
  EXPECT_EQ(u.front(), 0.0);
  EXPECT_EQ(u.back(), 1.0);
  const double step = c.Length() / 40;
  for (size_t i = 1; i < u.size(); ++i) EXPECT_NEAR(c.ArcLength(u[i - 1], u[i]), step, 1e-9);
  // On a circle equal arc length is equal angle.
  const auto v = FullCircle(1.0).EqualArcLengthParameters(9);
  for (int i = 0; i < 9; ++i) {
    const Point p = FullCircle(1.0).Evaluate(v[i]);
    EXPECT_NEAR(std::atan2(p.y(), p.x()) + (i > 4 ? 2 * std::numbers::pi : 0),
                i * std::numbers::pi / 4, 1e-9)
        << i;
  }
}

// Arc length from u_min to each of `us` by brute force: 8-point Gauss-Legendre on pieces of at
// most 1/32,768 of the domain (fine enough near a cusp), integrated in the order of u.
std::vector<double> FineArcLengths(const Curve& c, const std::vector<double>& us) {
  static constexpr double kX[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                   0.9602898564975363};
  static constexpr double kW[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                   0.1012285362903763};
  const auto piece = [&](double a, double b) {
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    double sum = 0.0;
    for (int i = 0; i < 4; ++i) {
      sum += kW[i] * (c.Derivatives(mid - half * kX[i], 1)[1].norm() +
                      c.Derivatives(mid + half * kX[i], 1)[1].norm());
    }
    return sum * half;
  };
  std::vector<size_t> order(us.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return us[a] < us[b]; });
  const double h = (c.u_max() - c.u_min()) / 32768;
  std::vector<double> out(us.size());
  double u = c.u_min(), s = 0.0;
  for (size_t i : order) {
    const int n = static_cast<int>(std::ceil((us[i] - u) / h));
    for (int k = 0; k < n; ++k) s += piece(u + (us[i] - u) * k / n, u + (us[i] - u) * (k + 1) / n);
    u = us[i];
    out[i] = s;
  }
  return out;
}

// Against the arc length of each parameter found, by brute force, and on a circle against the
// angle; targets out of order and past the ends too.
TEST(Curve, ParametersAtArcLengths) {
  for (bool rational : {false, true}) {
    const Curve c = RandomCurve(3, 9, 21, rational);
    const double length = c.Length();
    Rng rng(4);
    std::vector<double> s = {0.0};
    for (int i = 0; i < 200; ++i) s.push_back(rng.Uniform(0.0, length));
    std::sort(s.begin() + 1, s.begin() + 150);  // mostly ascending, then a shuffled tail
    const std::vector<double> u = c.ParametersAtArcLengths(s);
    ASSERT_EQ(u.size(), s.size());
    const std::vector<double> reference = FineArcLengths(c, u);
    for (size_t i = 0; i < s.size(); ++i) EXPECT_NEAR(reference[i], s[i], 1e-13 * length) << i;
    EXPECT_EQ(c.ParametersAtArcLengths({-1.0, 2.0 * length}),
              (std::vector<double>{c.u_min(), c.u_max()}));
  }
  // The same curve on knots 1,000 times larger: 1,000 times the parameters.
  const Curve c = RandomCurve(3, 9, 21);
  std::vector<double> knots = c.knots();
  for (double& k : knots) k *= 1000.0;
  const Curve scaled(3, knots, c.control_points());
  const std::vector<double> s = {0.1 * c.Length(), 0.5 * c.Length(), 0.9 * c.Length()};
  const std::vector<double> u = c.ParametersAtArcLengths(s), v = scaled.ParametersAtArcLengths(s);
  for (size_t i = 0; i < s.size(); ++i) EXPECT_NEAR(v[i], 1000.0 * u[i], 1e-9) << i;
  const Curve circle = FullCircle(1.0);
  std::vector<double> angles;
  for (int i = 0; i <= 360; ++i) angles.push_back(i * std::numbers::pi / 180.0);
  const std::vector<double> w = circle.ParametersAtArcLengths(angles);
  for (size_t i = 0; i + 1 < angles.size(); ++i) {
    const Point p = circle.Evaluate(w[i]);
    const double angle = std::atan2(p.y(), p.x());
    EXPECT_NEAR(angle < -1e-12 ? angle + 2 * std::numbers::pi : angle, angles[i], 1e-13) << i;
  }
}

TEST(Curve, ReversedRunsBackwards) {
  const Curve c = RandomCurve(3, 8, 12, true);
  const Curve r = c.Reversed();
  for (int i = 0; i <= 50; ++i) {
    const double u = i / 50.0;
    EXPECT_LT((r.Evaluate(u) - c.Evaluate(1.0 - u)).norm(), 1e-13);
  }
}

TEST(Curve, EditingAControlPointChangesOnlyItsSpans) {
  const Curve c = RandomCurve(3, 10, 31);
  for (int index : {0, 4, 9}) {
    Curve d = c;
    d.MoveControlPoint(index, {0.1, -0.2, 0.05});
    const auto [a, b] = c.InfluenceInterval(index);
    EXPECT_DOUBLE_EQ(a, c.knots()[index]);
    EXPECT_DOUBLE_EQ(b, c.knots()[index + 4]);
    for (int i = 0; i <= 2000; ++i) {
      const double u = i / 2000.0;
      const double diff = (d.Evaluate(u) - c.Evaluate(u)).norm();
      if (u < a || u > b) {
        EXPECT_LT(diff, 1e-14) << "index " << index << " u " << u;
      } else if (u > a && u < b) {
        EXPECT_GT(diff, 0.0) << "index " << index << " u " << u;
      }
    }
  }
  Curve e = c;
  EXPECT_THROW(e.MoveControlPoint(10, {0, 0, 0}), Error);
  EXPECT_THROW(e.MoveControlPoint(-1, {0, 0, 0}), Error);
}

TEST(Curve, RejectsInconsistentData) {
  EXPECT_THROW(Curve(0, {0, 1}, {{0, 0, 0}}), Error);
  EXPECT_THROW(Curve(2, {0, 0, 0, 1, 1}, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}), Error);
  EXPECT_THROW(Curve(2, {0, 0, 0.5, 1, 1, 1}, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}), Error);
  EXPECT_THROW(Curve(2, {0, 0, 0, 1, 1, 1}, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {1, -1, 1}), Error);
  EXPECT_THROW(Curve(1, {0, 0, 1, 1}, {{0, 0, 0}, {NAN, 0, 0}}), Error);
  EXPECT_THROW(Curve(1, {0, 0, 0.5, 0.5, 1, 1}, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {2, 2, 0}}),
               Error);  // interior multiplicity above the degree
}

}  // namespace
}  // namespace pbdvr::nurbs
