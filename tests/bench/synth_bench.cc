// Speed of the synthetic-data models: motion evaluation, the device models per record, and a
// whole generator run (dominated by SQLite writes).

#include <unistd.h>

#include <filesystem>

#include <benchmark/benchmark.h>

#include "pbdvr/synth/device_noise.h"
#include "pbdvr/synth/motion.h"
#include "pbdvr/synth/registry.h"

namespace {

using namespace pbdvr;
using namespace pbdvr::synth;

void BM_MotionPath(benchmark::State& state) {
  const std::vector<Eigen::Vector3d> via = {{0, 0, 0}, {0.2, 0.1, 0.15}, {0.4, 0, 0}};
  MotionOptions o;
  o.wiggle_rate_hz = 1.0;
  Rng rng(1);
  for (auto _ : state) {
    MotionPath path(via, o, rng);
    benchmark::DoNotOptimize(path.duration_s());
  }
}
BENCHMARK(BM_MotionPath);

void BM_HumanMotion120Hz(benchmark::State& state) {
  const std::vector<Eigen::Vector3d> via = {{0, 0, 0}, {0.2, 0.1, 0.15}, {0.4, 0, 0}};
  MotionOptions o;
  o.wiggle_rate_hz = 1.0;
  Rng rng(1);
  size_t samples = 0;
  for (auto _ : state) {
    const auto m = HumanMotion(via, 120.0, o, rng);
    samples += m.size();
    benchmark::DoNotOptimize(m.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(samples));
}
BENCHMARK(BM_HumanMotion120Hz);

void BM_MeasureTracker(benchmark::State& state) {
  const FastrakModel model;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(0.3, 0.1, 0.2));
  pose.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
  Rng rng(2);
  for (auto _ : state) benchmark::DoNotOptimize(MeasureTracker(pose, 0, 1, model, rng));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MeasureTracker);

void BM_MeasureGlove22(benchmark::State& state) {
  const CyberGloveModel model;
  const auto calib = DefaultGloveCalibration(1, 22);
  const std::vector<double> angles(22, 0.5);
  Rng rng(3);
  for (auto _ : state) benchmark::DoNotOptimize(MeasureGlove(angles, 0, 1, calib, model, rng));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MeasureGlove22);

void BM_Generator(benchmark::State& state, const char* name) {
  const std::string out = (std::filesystem::temp_directory_path() /
                           ("pbdvr_synth_bench_" + std::to_string(::getpid()) + ".db"))
                              .string();
  GeneratorRequest request;
  request.out = out;
  request.overwrite = true;
  for (auto _ : state) {
    ++request.random_seed;
    benchmark::DoNotOptimize(FindGenerator(name).run(request));
  }
  std::filesystem::remove(out);
}
BENCHMARK_CAPTURE(BM_Generator, ch4_exp1, "ch4-exp1")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Generator, reach, "reach")->Unit(benchmark::kMillisecond);

}  // namespace
