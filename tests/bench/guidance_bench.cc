// Speed of the chapter-6 chain: simulating an experiment, analysing its trials, Fitts fits.

#include <benchmark/benchmark.h>

#include "pbdvr/guidance/analysis.h"
#include "pbdvr/guidance/fitts.h"
#include "pbdvr/guidance/simulation.h"

namespace {

using namespace pbdvr::guidance;

void BM_SimulateExperiment1(benchmark::State& state) {
  SimulationOptions o;
  o.experiment = 1;
  o.subjects = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(SimulateExperiment(o).trials.size());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SimulateExperiment1)->Arg(20)->Arg(200);

void BM_AnalyzeTrials(benchmark::State& state) {
  SimulationOptions o;
  o.experiment = 1;
  o.subjects = static_cast<int>(state.range(0));
  const auto trials = SimulateExperiment(o).trials;
  for (auto _ : state) benchmark::DoNotOptimize(AnalyzeTrials({}, trials).cells.size());
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(trials.size()));
}
BENCHMARK(BM_AnalyzeTrials)->Arg(20)->Arg(200);

void BM_FitFitts(benchmark::State& state) {
  SimulationOptions o;
  o.experiment = 1;
  const auto summary = SummaryFromAnalysis(AnalyzeTrials({}, SimulateExperiment(o).trials));
  for (auto _ : state) benchmark::DoNotOptimize(FitFitts({}, summary).rows.size());
}
BENCHMARK(BM_FitFitts);

}  // namespace
