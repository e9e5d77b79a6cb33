// Clustering at the scale of issue 14: 1,500 demonstrations of 200 samples on the three
// routes of ch4-exp4. Each stage alone and the whole cluster stage; the second argument is
// the thread count (1 = one core, 0 = every core).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "bench_routes.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/traj/learn.h"

namespace {

using namespace pbdvr;

const std::vector<session::Demonstration>& Demos1500() {
  static const auto demos = bench::Routes(1500, 200);
  return demos;
}

const std::vector<traj::Path3>& Paths1500() {
  static const auto paths = [] {
    std::vector<traj::Path3> p;
    for (const auto& d : Demos1500()) p.push_back(d.position_m);
    return p;
  }();
  return paths;
}

void Threads(benchmark::State& state) {
  Paths1500();  // made before the timed loop
  SetDefaultThreads(static_cast<int>(state.range(0)));
  state.SetLabel(state.range(0) == 1 ? "1 thread" : "all threads");
}

void BM_Eq41Matrix1500x200(benchmark::State& state) {
  Threads(state);
  for (auto _ : state) benchmark::DoNotOptimize(traj::DistanceMatrix({}, Paths1500()));
  state.counters["pairs_per_s"] =
      benchmark::Counter(1500.0 * 1499 / 2, benchmark::Counter::kIsIterationInvariantRate);
  SetDefaultThreads(0);
}

// Argument: threads (the checks of the matrix and its working copy run on every core; the
// merges are serial).
void BM_AverageLink1500(benchmark::State& state) {
  Threads(state);
  const Eigen::MatrixXd d = traj::DistanceMatrix({}, Paths1500());
  traj::ClusterOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(traj::AverageLinkCluster(o, d));
  SetDefaultThreads(0);
}

void BM_ClusterStage1500x200(benchmark::State& state) {
  Threads(state);
  traj::ClusterStageOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(traj::RunClusterStage(o, Demos1500()));
  SetDefaultThreads(0);
}

void BM_DtwMatrix150x200(benchmark::State& state) {
  Threads(state);
  std::vector<traj::Path3> paths(Paths1500().begin(), Paths1500().begin() + 150);
  traj::DistanceOptions o;
  o.metric = traj::DistanceMetric::kDtw;
  for (auto _ : state) benchmark::DoNotOptimize(traj::DistanceMatrix(o, paths));
  SetDefaultThreads(0);
}

// Reading the demonstrations CSV of `pbdvr cluster` (1,500 x 200 samples, ~11 MB): in the
// whole command it cost more CPU than the distance matrix. Arguments: threads (1 = one core,
// 0 = every core), then 1 for the serial reader alone (a quote in a last comment line, which
// the parallel path leaves to it), 0 for the default path.
void BM_ReadDemosCsv1500x200(benchmark::State& state) {
  Threads(state);
  const bool serial = state.range(1) == 1;
  const std::string path =
      (std::filesystem::temp_directory_path() / "pbdvr_cluster_bench_demos.csv").string();
  session::WriteDemonstrationsCsv(path, Demos1500(), {});
  if (serial) std::ofstream(path, std::ios::app) << "# \"serial\"\n";
  state.SetLabel(std::string(state.range(0) == 1 ? "1 thread" : "all threads") +
                 (serial ? ", serial reader" : ""));
  for (auto _ : state) {
    benchmark::DoNotOptimize(session::LoadDemonstrations(std::vector<std::string>{path}, {}));
  }
  std::filesystem::remove(path);
  SetDefaultThreads(0);
}

// Threaded benchmarks: wall time (the goal of issue 14 is wall time on two cores) beside the
// CPU time of every thread.
BENCHMARK(BM_Eq41Matrix1500x200)
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_AverageLink1500)
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_ReadDemosCsv1500x200)
    ->Args({1, 1})
    ->Args({1, 0})
    ->Args({0, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_ClusterStage1500x200)
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_DtwMatrix150x200)
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
