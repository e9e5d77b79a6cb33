// Speed of the error-bounded NURBS fit (P&T 9.4.4) at 1e3..1e6 points, issue 14 (README
// "Benchmarks: NURBS"). Two kinds of data:
// - Capture: a hand moving for N / 120 s (120 Hz), so the curve's detail grows with N, the case
//   of long recordings (30 min at 120 Hz is 216,000 points); noise 0.5 mm, E = 2 mm;
// - Helix: 4 turns whatever N (denser sampling of the same shape), E = 25 mm as in the issue.
// The counters give the control points of the result.

#include <benchmark/benchmark.h>

#include <cmath>

#include "pbdvr/core/random.h"
#include "pbdvr/nurbs/fit.h"

namespace {

using pbdvr::nurbs::Points;

Points Capture(int count) {
  pbdvr::Rng rng(2);
  double freq[3][6], amp[3][6], phase[3][6];
  for (int a = 0; a < 3; ++a) {
    for (int c = 0; c < 6; ++c) {
      freq[a][c] = rng.Uniform(0.05, 0.8);
      amp[a][c] = rng.Uniform(0.01, 0.05);
      phase[a][c] = rng.Uniform(0.0, 6.28);
    }
  }
  Points pts(count);
  for (int i = 0; i < count; ++i) {
    const double t = i / 120.0;
    for (int a = 0; a < 3; ++a) {
      double v = 0.0;
      for (int c = 0; c < 6; ++c)
        v += amp[a][c] * std::sin(2 * M_PI * freq[a][c] * t + phase[a][c]);
      pts[i][a] = v + (i > 0 && i + 1 < count ? rng.Normal(0, 0.0005) : 0.0);
    }
  }
  return pts;
}

Points Helix(int count) {
  pbdvr::Rng rng(1);
  Points pts(count);
  for (int i = 0; i < count; ++i) {
    const double t = static_cast<double>(i) / (count - 1), a = 8 * M_PI * t;
    pts[i] = {0.1 * std::cos(a), 0.1 * std::sin(a), 0.2 * t};
    if (i > 0 && i + 1 < count) {
      pts[i] += rng.NormalVector3(0.001);
    }
  }
  return pts;
}

void Run(benchmark::State& state, const Points& pts, double tolerance_m) {
  pbdvr::nurbs::ErrorBoundOptions o;
  o.degree = 3;
  o.tolerance_m = tolerance_m;
  int control_points = 0;
  for (auto _ : state) {
    const auto r = pbdvr::nurbs::FitWithinErrorBound(o, pts);
    control_points = r.num_control_points;
    benchmark::DoNotOptimize(r);
  }
  state.counters["control_points"] = control_points;
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(pts.size()));
}

void BM_ErrorBoundCapture(benchmark::State& state) {
  Run(state, Capture(static_cast<int>(state.range(0))), 0.002);
}
BENCHMARK(BM_ErrorBoundCapture)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_ErrorBoundHelix(benchmark::State& state) {
  Run(state, Helix(static_cast<int>(state.range(0))), 0.025);
}
BENCHMARK(BM_ErrorBoundHelix)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
