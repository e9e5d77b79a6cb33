// Speed of the signal and HMM stages at the thesis's sizes (experiment 4: 12 demos of 159
// samples, 20-sample windows -> 14 frames of 16 bins per axis, L = 64, Q = 10, M = 2) and larger.

#include <benchmark/benchmark.h>

#include <cmath>

#include "hmm/test_models.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/core/random.h"
#include "pbdvr/hmm/inference.h"
#include "pbdvr/hmm/sample.h"
#include "pbdvr/hmm/train.h"
#include "pbdvr/signal/spectral_symbols.h"
#include "pbdvr/signal/stft.h"
#include "pbdvr/signal/vq.h"

namespace {

using namespace pbdvr;

Eigen::MatrixXd Demo(int n, uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd p(n, 3);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      p(i, c) =
          std::sin(0.03 * i * (c + 1) + 0.1 * static_cast<double>(seed)) + 0.01 * rng.Normal();
    }
  }
  return p;
}

void BM_Stft(benchmark::State& state) {
  const Eigen::MatrixXd demo = Demo(static_cast<int>(state.range(0)), 1);
  for (auto _ : state) benchmark::DoNotOptimize(signal::StftPerAxis(signal::StftOptions{}, demo));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Stft)->Arg(159)->Arg(10000)->Unit(benchmark::kMicrosecond);

// Spectral symbols of `demos` demos of `samples` samples: STFT + three codebooks of L = 64.
// Third argument: threads (1 = one core, 0 = every core; the 15 k-means attempts of the
// three axes share them). Issue 14's size is 1,000 x 500.
void BM_SpectralVq(benchmark::State& state) {
  std::vector<Eigen::MatrixXd> demos;
  for (int d = 0; d < state.range(0); ++d)
    demos.push_back(Demo(static_cast<int>(state.range(1)), d));
  SetDefaultThreads(static_cast<int>(state.range(2)));
  state.SetLabel(state.range(2) == 1 ? "1 thread" : "all threads");
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        signal::SpectralSymbols(signal::StftOptions{}, signal::VqOptions{}, demos));
  }
  SetDefaultThreads(0);
}
BENCHMARK(BM_SpectralVq)
    ->Args({12, 159, 0})
    ->Args({1000, 500, 1})
    ->Args({1000, 500, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()  // CPU of every thread, beside the wall time
    ->UseRealTime();

hmm::GaussianMixtureHmm ThesisModel(int dim, std::vector<Eigen::MatrixXd>* seqs, int count,
                                    int length) {
  Rng rng(7);
  std::vector<Eigen::MatrixXd> train;
  for (int k = 0; k < 12; ++k) {
    Eigen::MatrixXd s(30, dim);
    for (int t = 0; t < 30; ++t) {
      for (int d = 0; d < dim; ++d) s(t, d) = 2.0 * t + d + rng.Normal();
    }
    train.push_back(s);
  }
  hmm::HmmTrainOptions opt;
  opt.max_iterations = 5;
  const hmm::GaussianMixtureHmm model = hmm::TrainGmmHmm(opt, train).model;
  for (int k = 0; k < count; ++k) seqs->push_back(hmm::SampleGmmHmm(model, length, rng).obs);
  return model;
}

void BM_Forward(benchmark::State& state) {
  std::vector<Eigen::MatrixXd> seqs;
  const hmm::GaussianMixtureHmm model = ThesisModel(3, &seqs, 1, static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(hmm::LogLikelihood(model, seqs[0]));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Forward)->Arg(30)->Arg(1000)->Arg(100000)->Unit(benchmark::kMicrosecond);

// Baum-Welch to convergence (cap 50) on `count` sequences of `length` steps, Q = 10, M = 2, D = 3.
void BM_BaumWelch(benchmark::State& state) {
  std::vector<Eigen::MatrixXd> seqs;
  ThesisModel(3, &seqs, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  int iterations = 0;
  for (auto _ : state) {
    const hmm::GmmTrainResult r = hmm::TrainGmmHmm(hmm::HmmTrainOptions{}, seqs);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.loglik_history);
  }
  state.counters["bw_iterations"] = iterations;
}
BENCHMARK(BM_BaumWelch)
    ->Args({12, 30})
    ->Args({100, 200})
    ->Args({1000, 48})
    ->Unit(benchmark::kMillisecond);

// TrainGmmHmm on the issue-14 data of tests/hmm/train_test.cc (HeldOutLikelihoodNearTheGenerating-
// Model, seed 4: 12 sequences of 40-400 frames from a Q = 10, M = 2, D = 3 left-right model) with
// {restarts, split_merge}: {4, 0} the defaults before split and merge, {2, 6} the defaults now,
// {1, 0} the selection stage's (traj/selection.h). Starts and moves run in parallel: compare the
// process CPU time.
void BM_TrainIssue14(benchmark::State& state) {
  const hmm::GaussianMixtureHmm truth = hmm::testing::RandomLeftRightGmm(10, 2, 3, 4);
  Rng rng(104);
  std::vector<Eigen::MatrixXd> seqs;
  for (int k = 0; k < 12; ++k) {
    seqs.push_back(hmm::SampleGmmHmm(truth, static_cast<int>(rng.UniformInt(40, 400)), rng).obs);
  }
  hmm::HmmTrainOptions opt;
  opt.random_seed = 4;
  opt.restarts = static_cast<int>(state.range(0));
  opt.split_merge = static_cast<int>(state.range(1));
  double loglik = 0.0;
  for (auto _ : state) {
    const hmm::GmmTrainResult r = hmm::TrainGmmHmm(opt, seqs);
    loglik = r.loglik_history.back();
    benchmark::DoNotOptimize(r.loglik_history);
  }
  state.counters["train_loglik"] = loglik;
}
BENCHMARK(BM_TrainIssue14)
    ->Args({4, 0})
    ->Args({2, 6})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

// One Baum-Welch iteration exactly (fixed count), the unit cost at the thesis's size.
void BM_BaumWelchIteration(benchmark::State& state) {
  std::vector<Eigen::MatrixXd> seqs;
  const hmm::GaussianMixtureHmm model =
      ThesisModel(3, &seqs, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  hmm::HmmTrainOptions opt;
  opt.max_iterations = 1;
  for (auto _ : state) benchmark::DoNotOptimize(hmm::RefineGmmHmm(opt, model, seqs).loglik_history);
}
BENCHMARK(BM_BaumWelchIteration)->Args({12, 30})->Args({1000, 48})->Unit(benchmark::kMillisecond);

}  // namespace
