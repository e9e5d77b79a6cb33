// Interpolation, least squares and the error-bounded fit against independent references.

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/QR>

#include "pbdvr/core/error.h"
#include "pbdvr/nurbs/basis.h"
#include "pbdvr/nurbs/demo_fit.h"
#include "pbdvr/nurbs/demo_points.h"
#include "pbdvr/nurbs/fit.h"
#include "test_curves.h"
#include "testing/library_error.h"

namespace pbdvr::nurbs {
namespace {

using testing::RandomCurve;

// A noisy planar-ish path like a demonstration (m).
Points NoisyPath(int count, uint64_t seed, double noise = 0.003) {
  Rng rng(seed);
  Points pts;
  for (int i = 0; i < count; ++i) {
    const double t = static_cast<double>(i) / (count - 1);
    pts.push_back(Eigen::Vector3d(0.5 * t, 0.2 * std::sin(3.0 * t), 0.1 * t * t) +
                  rng.NormalVector3(noise));
  }
  return pts;
}

TEST(Parameterize, ChordAndCentripetal) {
  const Points pts = {{0, 0, 0}, {1, 0, 0}, {1, 4, 0}, {1, 4, 4}};
  const auto chord = ParameterizePoints(pts, Parameterization::kChord);
  EXPECT_DOUBLE_EQ(chord[1], 1.0 / 9);
  EXPECT_DOUBLE_EQ(chord[2], 5.0 / 9);
  EXPECT_DOUBLE_EQ(chord[3], 1.0);
  const auto cen = ParameterizePoints(pts, Parameterization::kCentripetal);
  EXPECT_DOUBLE_EQ(cen[1], 1.0 / 5);
  EXPECT_DOUBLE_EQ(cen[2], 3.0 / 5);
  EXPECT_THROW(ParameterizePoints({{1, 1, 1}, {1, 1, 1}}, Parameterization::kChord), Error);
}

TEST(Interpolate, PassesThroughItsPoints) {
  const Points pts = NoisyPath(12, 3, 0.01);
  for (Parameterization param : {Parameterization::kChord, Parameterization::kCentripetal}) {
    for (int p : {1, 2, 3, 5}) {
      InterpolationOptions o;
      o.degree = p;
      o.parameterization = param;
      const Curve c = Interpolate(o, pts);
      const auto u = ParameterizePoints(pts, param);
      for (size_t k = 0; k < pts.size(); ++k) {
        EXPECT_LT((c.Evaluate(u[k]) - pts[k]).norm(), 1e-12)
            << ToString(param) << " p=" << p << " k=" << k;
      }
    }
  }
}

TEST(Interpolate, EndTangentsAreMatched) {
  const Points pts = NoisyPath(6, 4, 0.01);
  InterpolationOptions o;
  o.use_end_tangents = true;
  o.start_tangent = {1, 0, 0};
  o.end_tangent = {0, 1, 1};
  const Curve c = Interpolate(o, pts);
  EXPECT_EQ(c.num_control_points(), 8);
  EXPECT_LT((c.Derivatives(0, 1)[1] - o.start_tangent).norm(), 1e-11);
  EXPECT_LT((c.Derivatives(1, 1)[1] - o.end_tangent).norm(), 1e-11);
  const auto u = ParameterizePoints(pts, Parameterization::kChord);
  for (size_t k = 0; k < pts.size(); ++k) EXPECT_LT((c.Evaluate(u[k]) - pts[k]).norm(), 1e-12);
}

TEST(Interpolate, BadInput) {
  InterpolationOptions o;
  EXPECT_THROW(Interpolate(o, {{0, 0, 0}}), Error);
  EXPECT_THROW(Interpolate(o, {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {2, 0, 0}}), Error);
  EXPECT_THROW(Interpolate(o, {{0, 0, 0}, {NAN, 0, 0}, {2, 0, 0}}), Error);
}

TEST(LeastSquaresKnots, Eq969Table) {
  // m + 1 = 10 points, uniform parameters u_k = k/9, p = 3, n + 1 = 6: d = 10/3.
  std::vector<double> u(10);
  for (int k = 0; k < 10; ++k) u[k] = k / 9.0;
  const auto k = LeastSquaresKnots(u, 3, 6);
  ASSERT_EQ(k.size(), 10u);
  // j = 1: jd = 10/3, i = 3, a = 1/3: (2/3) u2 + (1/3) u3; j = 2: i = 6, a = 2/3.
  EXPECT_NEAR(k[4], (2.0 / 3 * 2 + 1.0 / 3 * 3) / 9, 1e-15);
  EXPECT_NEAR(k[5], (1.0 / 3 * 5 + 2.0 / 3 * 6) / 9, 1e-15);
  // Centered: fractional index jd - 1/2 = 17/6 and 37/6, mirror images about m/2 = 4.5.
  const auto c = CenteredLeastSquaresKnots(u, 3, 6);
  EXPECT_NEAR(c[4], 17.0 / 6 / 9, 1e-15);
  EXPECT_NEAR(c[5], 37.0 / 6 / 9, 1e-15);
  EXPECT_NEAR(c[4] + c[5], 1.0, 1e-15);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(k[i], 0.0);
    EXPECT_EQ(k[6 + i], 1.0);
  }
}

TEST(LeastSquares, RecoversACurveOfTheSameDegreeAndKnots) {
  for (KnotPlacement placement : {KnotPlacement::kCentered, KnotPlacement::kPiegl}) {
    for (int p : {2, 3, 4}) {
      Rng rng(p);
      std::vector<double> u(60);
      for (auto& x : u) x = rng.Uniform();
      std::sort(u.begin(), u.end());
      u.front() = 0.0, u.back() = 1.0;
      const int count = 9;
      const auto knots = placement == KnotPlacement::kPiegl
                             ? LeastSquaresKnots(u, p, count)
                             : CenteredLeastSquaresKnots(u, p, count);
      Rng prng(100 + p);
      Points ctrl;
      for (int i = 0; i < count; ++i) ctrl.push_back(prng.UniformVector3(0.0, 1.0));
      const Curve truth(p, knots, ctrl);
      Points pts;
      for (double x : u) pts.push_back(truth.Evaluate(x));
      LeastSquaresOptions o;
      o.degree = p;
      o.num_control_points = count;
      o.knot_placement = placement;
      const FitResult r = FitLeastSquares(o, pts, u);
      ASSERT_EQ(r.curve.num_control_points(), count);
      for (int i = 0; i < count; ++i) {
        EXPECT_LT((r.curve.control_points()[i] - ctrl[i]).norm(), 1e-10)
            << ToString(placement) << p << i;
        EXPECT_NEAR(r.curve.knots()[i], knots[i], 1e-15);
      }
      EXPECT_LT(r.max_error_m, 1e-10);
    }
  }
}

TEST(LeastSquares, MatchesADenseReferenceSolve) {
  const Points pts = NoisyPath(200, 9);
  LeastSquaresOptions o;
  o.num_control_points = 14;
  const FitResult r = FitLeastSquares(o, pts);
  // Reference: the overdetermined system N P = R solved by QR (no normal equations).
  const auto u = ParameterizePoints(pts, Parameterization::kChord);
  const auto& knots = r.curve.knots();
  const int n = 13, p = 3, m = 199;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m - 1, n - 1);
  Eigen::MatrixXd b(m - 1, 3);
  for (int k = 1; k < m; ++k) {
    const int span = FindSpan(p, knots, n + 1, u[k]);
    const auto N = BasisFunctions(span, u[k], p, knots);
    Eigen::Vector3d rk = pts[k];
    for (int j = 0; j <= p; ++j) {
      const int i = span - p + j;
      if (i == 0)
        rk -= N[j] * pts[0];
      else if (i == n)
        rk -= N[j] * pts[m];
      else
        a(k - 1, i - 1) = N[j];
    }
    b.row(k - 1) = rk.transpose();
  }
  const Eigen::MatrixXd x = a.colPivHouseholderQr().solve(b);
  for (int i = 1; i < n; ++i) {
    EXPECT_LT((r.curve.control_points()[i] - x.row(i - 1).transpose()).norm(), 1e-10) << i;
  }
  EXPECT_EQ(r.curve.control_points().front(), pts.front());
  EXPECT_EQ(r.curve.control_points().back(), pts.back());
}

TEST(LeastSquares, ReversedPointsGiveTheReversedCurve) {
  const Points pts = NoisyPath(57, 13);
  const Points rev(pts.rbegin(), pts.rend());
  LeastSquaresOptions o;
  o.num_control_points = 11;
  const Curve a = FitLeastSquares(o, pts).curve;
  const Curve b = FitLeastSquares(o, rev).curve.Reversed();
  for (int i = 0; i <= 200; ++i) {
    EXPECT_LT((a.Evaluate(i / 200.0) - b.Evaluate(i / 200.0)).norm(), 1e-9);
  }
}

TEST(LeastSquares, ParameterCorrectionDoesNotIncreaseTheError) {
  const Points pts = NoisyPath(80, 21, 0.0);
  LeastSquaresOptions o;
  o.num_control_points = 6;
  o.parameterization = Parameterization::kUniform;
  const FitResult plain = FitLeastSquares(o, pts);
  o.parameter_correction_iterations = 5;
  const FitResult corrected = FitLeastSquares(o, pts);
  EXPECT_EQ(corrected.iterations, 5);
  EXPECT_LE(corrected.rms_error_m, plain.rms_error_m * 1.0001);
}

TEST(LeastSquares, BadInput) {
  LeastSquaresOptions o;
  o.num_control_points = 10;
  EXPECT_THROW(FitLeastSquares(o, NoisyPath(9, 1)), Error);  // fewer points than control points
  Points same(20, Point(1, 2, 3));
  EXPECT_THROW(FitLeastSquares(o, same), Error);  // coincident points
  Points nan = NoisyPath(20, 1);
  nan[5].y() = NAN;
  EXPECT_THROW(FitLeastSquares(o, nan), Error);
  o.num_control_points = 2;
  // Below degree + 1: the options' Check() text, as an Error.
  EXPECT_EQ(pbdvr::testing::LibraryErrorOf([&] { FitLeastSquares(o, NoisyPath(20, 1)); }),
            o.Check());
  o.num_control_points = 5;
  std::vector<double> bad_params(20, 0.5);
  EXPECT_THROW(FitLeastSquares(o, NoisyPath(20, 1), bad_params), Error);
}

double DenseDistance(const Curve& c, const Point& q) {
  double best = 1e300, best_u = 0;
  for (int i = 0; i <= 20000; ++i) {
    const double d = (c.Evaluate(i / 20000.0) - q).norm();
    if (d < best) best = d, best_u = i / 20000.0;
  }
  // Golden-section refinement around the best sample.
  double lo = std::max(0.0, best_u - 1e-4), hi = std::min(1.0, best_u + 1e-4);
  for (int it = 0; it < 60; ++it) {
    const double a = lo + (hi - lo) * 0.382, b = lo + (hi - lo) * 0.618;
    if ((c.Evaluate(a) - q).norm() < (c.Evaluate(b) - q).norm())
      hi = b;
    else
      lo = a;
  }
  return std::min(best, (c.Evaluate(0.5 * (lo + hi)) - q).norm());
}

TEST(ErrorBound, NeverExceedsTheTolerance) {
  for (double tol : {0.002, 0.012, 0.02, 0.04}) {
    for (int p : {1, 2, 3}) {
      const Points pts = NoisyPath(150, 17 + p, 0.004);
      ErrorBoundOptions o;
      o.degree = p;
      o.tolerance_m = tol;
      const FitResult r = FitWithinErrorBound(o, pts);
      EXPECT_EQ(r.status, FitStatus::kOk) << r.message;
      EXPECT_EQ(r.curve.degree(), p);
      EXPECT_LE(r.max_error_m, tol);
      // Above the noise (0.004 per axis) the curve is much smaller than the data.
      if (tol >= 0.012) {
        EXPECT_LT(r.num_control_points, static_cast<int>(pts.size()) / 2);
      }
      EXPECT_EQ(r.num_control_points, r.curve.num_control_points());
      for (size_t k = 0; k < pts.size(); ++k) {
        EXPECT_LE(r.curve.DistanceTo(pts[k]), tol) << "tol " << tol << " p " << p << " k " << k;
        if (k % 5 == 0) {
          EXPECT_LE(DenseDistance(r.curve, pts[k]), tol * (1 + 1e-6));
        }
      }
      EXPECT_EQ(r.curve.Evaluate(0), pts.front());
      EXPECT_LT((r.curve.Evaluate(1) - pts.back()).norm(), 1e-15);
    }
  }
}

TEST(ErrorBound, LargerToleranceUsesFewerControlPoints) {
  const Points pts = NoisyPath(300, 5, 0.002);
  ErrorBoundOptions o;
  o.tolerance_m = 0.001;
  const int tight = FitWithinErrorBound(o, pts).num_control_points;
  o.tolerance_m = 0.01;
  const int loose = FitWithinErrorBound(o, pts).num_control_points;
  EXPECT_LT(2 * loose, tight);
}

TEST(ErrorBound, SmoothCurveNeedsFewControlPoints) {
  // 401 points on a (strongly curved) cubic, evenly spaced along it: E = 1e-4 m keeps a small
  // fraction of them (P&T's greedy removal does not find the 6 control points of the truth).
  const Curve truth = RandomCurve(3, 6, 2);
  Points pts;
  for (double u : truth.EqualArcLengthParameters(401)) pts.push_back(truth.Evaluate(u));
  ErrorBoundOptions o;
  o.tolerance_m = 1e-4;
  const FitResult r = FitWithinErrorBound(o, pts);
  EXPECT_LE(r.max_error_m, 1e-4);
  EXPECT_LE(r.num_control_points, 80);
}

TEST(ErrorBound, RepeatedParametersFromSeveralDemonstrations) {
  Points pts;
  std::vector<double> u;
  for (int k = 0; k <= 30; ++k) {
    for (double off : {-0.01, 0.01}) {
      const double t = k / 30.0;
      pts.emplace_back(t, off + 0.1 * std::sin(4 * t), 0);
      u.push_back(t);
    }
  }
  pts.insert(pts.begin(), Point(0, 0, 0));
  u.insert(u.begin(), 0.0);
  pts.emplace_back(1, 0.1 * std::sin(4.0), 0);
  u.push_back(1.0);
  ErrorBoundOptions o;
  o.tolerance_m = 0.015;
  const FitResult r = FitWithinErrorBound(o, pts, u);
  EXPECT_EQ(r.status, FitStatus::kOk);
  for (const auto& q : pts) EXPECT_LE(r.curve.DistanceTo(q), 0.015);
}

TEST(ErrorBound, BadInput) {
  ErrorBoundOptions o;
  for (const double tolerance : {0.0, -1.0}) {
    o.tolerance_m = tolerance;
    EXPECT_FALSE(o.Check().empty());
    EXPECT_EQ(pbdvr::testing::LibraryErrorOf([&] { FitWithinErrorBound(o, NoisyPath(20, 1)); }),
              o.Check());
  }
  o.tolerance_m = 0.01;
  EXPECT_THROW(FitWithinErrorBound(o, {{1, 1, 1}}), Error);
  EXPECT_THROW(FitWithinErrorBound(o, Points(10, Point(1, 1, 1))), Error);
  Points nan = NoisyPath(20, 1);
  nan[3].x() = INFINITY;
  EXPECT_THROW(FitWithinErrorBound(o, nan), Error);
}

// `pbdvr nurbs fit`'s stage: the size of the fit has no default, both fits recover points on a
// straight segment (analytic: zero error), and the result is the order-then-fit a caller would
// write by hand.
TEST(DemoFit, RequiresItsSizeAndFitsAStraightSegment) {
  std::vector<Points> demos(2);  // one segment, sampled twice at different rates
  for (int i = 0; i <= 40; ++i) demos[0].push_back(Point(0.4, 0.2, 0.1) * (i / 40.0));
  for (int i = 0; i <= 25; ++i) demos[1].push_back(Point(0.4, 0.2, 0.1) * (i / 25.0));
  DemoFitOptions o;
  EXPECT_EQ(o.order,
            PointOrder::kDistance);  // the thesis's order (learn's stage defaults to arclength)
  EXPECT_EQ(o.Check(), "--method lsq needs --control-points N");
  EXPECT_THROW(FitDemonstrations(o, demos), Error);
  o.lsq.num_control_points = 6;
  ASSERT_EQ(o.Check(), "");
  const FitResult lsq = FitDemonstrations(o, demos);
  EXPECT_LT(lsq.max_error_m, 1e-9);
  const OrderedPoints pts = OrderDemonstrationPoints(demos, o.order);
  const FitResult by_hand = FitLeastSquares(o.lsq, pts.points, pts.params);
  ASSERT_EQ(lsq.curve.num_control_points(), by_hand.curve.num_control_points());
  for (int i = 0; i < lsq.curve.num_control_points(); ++i) {
    EXPECT_EQ(lsq.curve.control_points()[i], by_hand.curve.control_points()[i]);
  }

  o.method = DemoFitMethod::kErrorBound;
  EXPECT_NE(o.Check(), "");  // no tolerance given
  o.tolerance_m = 0.001;
  o.lsq.degree = 2;
  EXPECT_EQ(o.ErrorBound().degree, 2);  // degree and parameterization serve both fits
  const FitResult bound = FitDemonstrations(o, demos);
  EXPECT_EQ(bound.status, FitStatus::kOk);
  EXPECT_LE(bound.max_error_m, o.tolerance_m);
  EXPECT_EQ(bound.curve.degree(), 2);
}

}  // namespace
}  // namespace pbdvr::nurbs
