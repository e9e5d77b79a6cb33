// Trajectory learning (thesis algorithm 4): each stage and the whole `learn` pipeline on
// ch4-exp4 (12 demos x 159 samples) and on 1,000 demos x 500 samples (three routes).

#include <benchmark/benchmark.h>

#include <string>

#include "bench_routes.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/signal/spectral_symbols.h"
#include "pbdvr/synth/ch4_learning.h"
#include "pbdvr/traj/learn.h"

namespace {

using namespace pbdvr;

const std::vector<session::Demonstration>& Exp4() {
  static const auto demos = synth::Ch4Exp4Demos(1);
  return demos;
}

// 1,000 demonstrations of 500 samples on the three routes of ch4-exp4.
const std::vector<session::Demonstration>& Large() {
  static const auto demos = bench::Routes(1000, 500, 7);
  return demos;
}

const std::vector<session::Demonstration>& Input(int which) { return which ? Large() : Exp4(); }

void BM_ClusterStage(benchmark::State& state) {
  const auto& demos = Input(static_cast<int>(state.range(0)));
  traj::ClusterStageOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(traj::RunClusterStage(o, demos));
  state.SetLabel(state.range(0) ? "1000x500" : "ch4-exp4");
}

void BM_DistanceMatrix(benchmark::State& state) {
  const auto& demos = Input(static_cast<int>(state.range(0)));
  std::vector<traj::Path3> paths;
  for (const auto& d : demos) paths.push_back(d.position_m);
  traj::DistanceOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(traj::DistanceMatrix(o, paths));
  state.SetLabel(state.range(0) ? "1000x500 eq. 4.1" : "ch4-exp4 eq. 4.1");
}

void BM_DtwMatrixExp4(benchmark::State& state) {
  std::vector<traj::Path3> paths;
  for (const auto& d : Exp4()) paths.push_back(d.position_m);
  traj::DistanceOptions o;
  o.metric = traj::DistanceMetric::kDtw;
  for (auto _ : state) benchmark::DoNotOptimize(traj::DistanceMatrix(o, paths));
}

void BM_AverageLink(benchmark::State& state) {
  const auto& demos = Input(static_cast<int>(state.range(0)));
  std::vector<traj::Path3> paths;
  for (const auto& d : demos) paths.push_back(d.position_m);
  const Eigen::MatrixXd d = traj::DistanceMatrix({}, paths);
  traj::ClusterOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(traj::AverageLinkCluster(o, d));
  state.SetLabel(state.range(0) ? "1000 demos" : "12 demos");
}

void BM_Selection(benchmark::State& state) {
  const auto& demos = Input(static_cast<int>(state.range(0)));
  const auto clusters = traj::RunClusterStage({}, demos);
  traj::SelectionOptions o;
  o.mode = static_cast<traj::SelectionMode>(state.range(1));  // thesis, discrete, continuous
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        traj::SelectConsistent(o, {}, clusters.equalized, clusters.clustering.labels));
  }
  state.SetLabel((state.range(0) ? "1000x500 " : "ch4-exp4 ") +
                 std::string(traj::ToString(o.mode)));
}

// STFT + k-means VQ (three codebooks of L = 64); range(1): threads (1, or 0 = every core).
void BM_SpectralSymbols(benchmark::State& state) {
  const auto& demos = Input(static_cast<int>(state.range(0)));
  const auto clusters = traj::RunClusterStage({}, demos);
  SetDefaultThreads(static_cast<int>(state.range(1)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(signal::SpectralSymbols({}, {}, clusters.equalized));
  }
  SetDefaultThreads(0);
  state.SetLabel(std::string(state.range(0) ? "1000x500" : "ch4-exp4") +
                 (state.range(1) == 1 ? ", 1 thread" : ", all threads"));
}

void BM_Learn(benchmark::State& state) {
  const auto& demos = Input(static_cast<int>(state.range(0)));
  traj::LearnOptions o;
  SetDefaultThreads(static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(traj::RunLearn(o, demos));
  SetDefaultThreads(0);
  state.SetLabel(std::string(state.range(0) ? "1000x500" : "ch4-exp4") +
                 (state.range(1) == 1 ? ", 1 thread" : ", all threads"));
}

BENCHMARK(BM_DistanceMatrix)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DtwMatrixExp4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AverageLink)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClusterStage)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SpectralSymbols)
    ->Args({0, 0})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_Selection)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond);
// Wall time (issue 14's goals are wall time on two cores) beside the CPU time of every thread.
BENCHMARK(BM_Learn)
    ->Args({0, 1})
    ->Args({0, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_Learn)
    ->Args({1, 0})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
