// Speed of NURBS fitting and evaluation at 1e2..1e5 points (README "Benchmarks: NURBS"), and of
// the robot-ready trajectory made from a fit.

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "pbdvr/core/random.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/traj/trajectory_export.h"

namespace {

using pbdvr::nurbs::Points;

Points NoisyPath(int count) {
  pbdvr::Rng rng(1);
  Points pts;
  pts.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double t = static_cast<double>(i) / (count - 1);
    pts.push_back(Eigen::Vector3d(0.5 * t, 0.2 * std::sin(6.0 * t), 0.1 * std::cos(4.0 * t)) +
                  rng.NormalVector3(0.002));
  }
  return pts;
}

// The sizes most benchmarks here run at: 1e2, 1e3, 1e4 and 1e5 points (or evaluations).
void PointCounts(benchmark::internal::Benchmark* b) {
  b->RangeMultiplier(10)->Range(100, 100000)->Unit(benchmark::kMillisecond);
}

// The least-squares fit of 50 control points to NoisyPath(1000), which the evaluation and
// trajectory benchmarks run on.
pbdvr::nurbs::Curve Fit50() {
  pbdvr::nurbs::LeastSquaresOptions o;
  o.num_control_points = 50;
  return pbdvr::nurbs::FitLeastSquares(o, NoisyPath(1000)).curve;
}

// Least squares with 50 control points (clamped ends, knots by eq. 9.69, banded LDLT).
void BM_FitLeastSquares(benchmark::State& state) {
  const Points pts = NoisyPath(static_cast<int>(state.range(0)));
  pbdvr::nurbs::LeastSquaresOptions o;
  o.num_control_points = 50;
  for (auto _ : state) benchmark::DoNotOptimize(pbdvr::nurbs::FitLeastSquares(o, pts));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_FitLeastSquares)->Apply(PointCounts);

// Least squares where the control points grow with the data (one per 10 points, up to 10,000).
void BM_FitLeastSquaresManyControlPoints(benchmark::State& state) {
  const Points pts = NoisyPath(static_cast<int>(state.range(0)));
  pbdvr::nurbs::LeastSquaresOptions o;
  o.num_control_points = static_cast<int>(state.range(0) / 10);
  for (auto _ : state) benchmark::DoNotOptimize(pbdvr::nurbs::FitLeastSquares(o, pts));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_FitLeastSquaresManyControlPoints)->Apply(PointCounts);

// Error-bounded global approximation (E = 5 mm).
void BM_FitErrorBound(benchmark::State& state) {
  const Points pts = NoisyPath(static_cast<int>(state.range(0)));
  pbdvr::nurbs::ErrorBoundOptions o;
  o.tolerance_m = 0.005;
  for (auto _ : state) benchmark::DoNotOptimize(pbdvr::nurbs::FitWithinErrorBound(o, pts));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_FitErrorBound)->RangeMultiplier(10)->Range(100, 10000)->Unit(benchmark::kMillisecond);

// Point evaluation of a 50-control-point cubic at N parameters.
void BM_Evaluate(benchmark::State& state) {
  pbdvr::nurbs::LeastSquaresOptions o;
  o.num_control_points = 50;
  const auto curve = pbdvr::nurbs::FitLeastSquares(o, NoisyPath(1000)).curve;
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += curve.Evaluate(static_cast<double>(i) / (n - 1)).x();
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_Evaluate)->Apply(PointCounts);

// Evaluation with first and second derivatives.
void BM_EvaluateDerivatives(benchmark::State& state) {
  const auto curve = Fit50();
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
      sum += curve.Derivatives(static_cast<double>(i) / (n - 1), 2)[2].x();
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_EvaluateDerivatives)->Apply(PointCounts);

// The parameters at N equally spaced arc lengths of a 50-control-point fit (the trajectory
// export's inversion: one adaptive arc-length table, then Newton per value).
void BM_ParametersAtArcLengths(benchmark::State& state) {
  const auto curve = Fit50();
  const int n = static_cast<int>(state.range(0));
  const double length = curve.Length();
  std::vector<double> s(n);
  for (int i = 0; i < n; ++i) s[i] = length * i / (n - 1);
  for (auto _ : state) benchmark::DoNotOptimize(curve.ParametersAtArcLengths(s));
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_ParametersAtArcLengths)->Apply(PointCounts);

// A robot-ready trajectory from that fit at 100 Hz (about 1,000 waypoints, the deviation from
// the 1,000 points included) and its JSON file's text.
void BM_ExportTrajectory(benchmark::State& state) {
  const Points pts = NoisyPath(1000);
  const auto curve = Fit50();
  for (auto _ : state) benchmark::DoNotOptimize(pbdvr::traj::ExportTrajectory({}, curve, pts));
}
BENCHMARK(BM_ExportTrajectory)->Unit(benchmark::kMillisecond);

void BM_TrajectoryJsonText(benchmark::State& state) {
  const auto curve = Fit50();
  const auto trajectory = pbdvr::traj::ExportTrajectory({}, curve);
  for (auto _ : state) benchmark::DoNotOptimize(pbdvr::traj::TrajectoryJsonText(trajectory));
  state.SetItemsProcessed(state.iterations() * trajectory.waypoints.size());
}
BENCHMARK(BM_TrajectoryJsonText)->Unit(benchmark::kMillisecond);

}  // namespace
