#include "pbdvr/traj/selection.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <set>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/hmm/inference.h"
#include "pbdvr/signal/spectral_symbols.h"
#include "pbdvr/synth/ch4_learning.h"
#include "pbdvr/traj/learn.h"

namespace pbdvr::traj {
namespace {

Eigen::MatrixXd ToMatrix(const session::Demonstration& d) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(d.position_m.size()), 3);
  for (size_t k = 0; k < d.position_m.size(); ++k) m.row(k) = d.position_m[k].transpose();
  return m;
}

std::vector<Eigen::MatrixXd> Exp5(uint64_t seed) {
  std::vector<Eigen::MatrixXd> demos;
  for (const auto& d : synth::Ch4Exp5Demos(seed)) demos.push_back(ToMatrix(d));
  return demos;
}

TEST(Selection, KeepsTheHighestLogLikelihoodsOfEachCluster) {
  const auto demos = Exp5(3);
  // Two clusters: {0, 1, 4} and {2, 3}.
  const std::vector<int> labels = {1, 1, 2, 2, 1};
  for (const SelectionMode mode :
       {SelectionMode::kThesis, SelectionMode::kDiscrete, SelectionMode::kContinuous}) {
    SelectionOptions o;
    o.mode = mode;
    FeatureOptions f;
    const SelectionResult r = SelectConsistent(o, f, demos, labels);
    ASSERT_EQ(r.clusters.size(), 2u);
    for (const auto& c : r.clusters) {
      ASSERT_TRUE(c.trained) << ToString(mode);
      ASSERT_EQ(c.loglik.size(), c.members.size());
      std::set<int> want, got(c.members.begin(), c.members.end());
      for (size_t i = 0; i < labels.size(); ++i) {
        if (labels[i] == c.cluster) want.insert(static_cast<int>(i));
      }
      EXPECT_EQ(got, want);
      // Exactly n selected, and no unselected demo scores higher than a selected one.
      EXPECT_EQ(std::count(c.selected.begin(), c.selected.end(), true), 2);
      double worst_selected = INFINITY, best_rejected = -INFINITY;
      for (size_t k = 0; k < c.members.size(); ++k) {
        EXPECT_TRUE(std::isfinite(c.loglik[k]));
        if (c.selected[k])
          worst_selected = std::min(worst_selected, c.loglik[k]);
        else
          best_rejected = std::max(best_rejected, c.loglik[k]);
      }
      EXPECT_GE(worst_selected, best_rejected);
      EXPECT_TRUE(std::is_sorted(c.loglik.rbegin(), c.loglik.rend()));
      // Baum-Welch never lowers the total likelihood (figure 4.12 is non-decreasing).
      ASSERT_GE(c.convergence.size(), 2u);
      for (size_t k = 1; k < c.convergence.size(); ++k) {
        EXPECT_GE(c.convergence[k], c.convergence[k - 1] - 1e-6 * std::abs(c.convergence[k]));
      }
    }
  }
}

TEST(Selection, ScoresAreTheForwardLogLikelihoodOfAnIndependentlyTrainedModel) {
  // Same features and training options through the signal and hmm APIs directly.
  const auto demos = Exp5(4);
  const std::vector<int> labels(demos.size(), 1);
  SelectionOptions o;
  FeatureOptions f;
  const SelectionResult r = SelectConsistent(o, f, demos, labels);
  const auto sym = signal::SpectralSymbols(f.stft, f.vq, demos);
  // Thesis mode: each axis's code words renumbered by the energy of their bins outside the main
  // lobe of the window's spectrum around DC. Reference: the DFT of the window itself (MATLAB's
  // hamming(20), zero-padded to 30): bins 1-2 hold 72% and 23% of the DC's amplitude, from bin 3
  // on at most 1.7% (the lobe's null lies at 30 * 2 / 19 = 3.16 bins, the side lobes at 0.3-0.9%).
  const int n = f.stft.window_samples, nfft = f.stft.fft_length;
  auto leak = [&](int k) {
    std::complex<double> sum = 0.0;
    for (int j = 0; j < n; ++j) {
      const double w = 0.54 - 0.46 * std::cos(2.0 * M_PI * j / (n - 1));
      sum += w * std::polar(1.0, -2.0 * M_PI * k * j / nfft);
    }
    return std::abs(sum);
  };
  int first_bin = 1;
  while (leak(first_bin) >= 0.02 * leak(0)) ++first_bin;
  ASSERT_EQ(first_bin, 3);
  for (int k = first_bin; k <= nfft / 2; ++k) EXPECT_LT(leak(k), 0.02 * leak(0)) << k;
  std::vector<std::vector<int>> index(3);
  for (int a = 0; a < 3; ++a) {
    const Eigen::MatrixXd& w = sym.codebooks[a].codewords;
    std::vector<std::pair<double, int>> by_energy;
    for (int l = 0; l < w.rows(); ++l) {
      by_energy.push_back({w.row(l).tail(w.cols() - first_bin).squaredNorm(), l});
    }
    std::sort(by_energy.begin(), by_energy.end());  // ties: lower canonical index first
    index[a].resize(by_energy.size());
    for (size_t r = 0; r < by_energy.size(); ++r) index[a][by_energy[r].second] = r;
  }
  std::vector<Eigen::MatrixXd> seqs;
  for (const auto& s : sym.symbols) {
    Eigen::MatrixXd o(s.rows(), 3);
    for (int t = 0; t < s.rows(); ++t) {
      for (int a = 0; a < 3; ++a) o(t, a) = index[a][s(t, a)];
    }
    seqs.push_back(o);
  }
  const auto model = hmm::TrainGmmHmm(f.hmm, seqs).model;
  const auto& c = r.clusters[0];
  for (size_t k = 0; k < c.members.size(); ++k) {
    EXPECT_NEAR(c.loglik[k], hmm::LogLikelihood(model, seqs[c.members[k]]), 1e-9);
  }
}

TEST(Selection, SmallClustersAreNotTrained) {
  const auto demos = Exp5(5);
  const std::vector<int> labels = {1, 1, 1, 1, 2};  // cluster 2 has one demo (< n = 2)
  const SelectionResult r = SelectConsistent({}, {}, demos, labels);
  ASSERT_EQ(r.clusters.size(), 2u);
  EXPECT_TRUE(r.clusters[0].trained);
  EXPECT_FALSE(r.clusters[1].trained);
  EXPECT_EQ(r.clusters[1].members, std::vector<int>{4});
  EXPECT_EQ(r.clusters[1].selected, std::vector<bool>{true});
  EXPECT_TRUE(r.clusters[1].loglik.empty());
}

TEST(Selection, WigglyDemonstrationIsUsuallyRejected) {
  // Thesis experiment 5 in miniature: the fifth (wiggly) demonstration must be rejected in
  // most of a few repetitions with different seeds (the report measures the rate).
  const auto demos = Exp5(1);
  const std::vector<int> labels(demos.size(), 1);
  int rejected = 0;
  const int reps = 10;
  for (int s = 1; s <= reps; ++s) {
    FeatureOptions f;
    f.vq.random_seed = s;
    f.hmm.random_seed = s;
    const auto r = SelectConsistent({}, f, demos, labels);
    const auto& c = r.clusters[0];
    for (size_t k = 0; k < c.members.size(); ++k) {
      if (c.members[k] == 4 && !c.selected[k]) ++rejected;
    }
  }
  EXPECT_GE(rejected, 7);
}

TEST(Selection, IdenticalDemonstrationsGiveEqualFiniteScores) {
  const auto demos = Exp5(6);
  const std::vector<Eigen::MatrixXd> same(4, demos[0]);
  const auto r = SelectConsistent({}, {}, same, {1, 1, 1, 1});
  const auto& c = r.clusters[0];
  for (double l : c.loglik) {
    EXPECT_TRUE(std::isfinite(l));
    EXPECT_NEAR(l, c.loglik[0], 1e-9 * std::abs(l));
  }
  // Ties keep input order.
  EXPECT_EQ(c.members, (std::vector<int>{0, 1, 2, 3}));
}

TEST(Selection, BadInputsAreErrors) {
  const auto demos = Exp5(7);
  std::vector<Eigen::MatrixXd> short_demos;
  for (const auto& d : demos) short_demos.push_back(d.topRows(60));  // 5 frames < 10 states
  EXPECT_THROW(SelectConsistent({}, {}, short_demos, {1, 1, 1, 1, 1}), Error);
  EXPECT_THROW(SelectConsistent({}, {}, demos, {1, 1}), Error);
  EXPECT_THROW(SelectConsistent({}, {}, {}, {}), Error);
  auto nan = demos;
  nan[2](7, 1) = std::nan("");
  EXPECT_THROW(SelectConsistent({}, {}, nan, {1, 1, 1, 1, 1}), Error);
  SelectionOptions bad;
  bad.mode = static_cast<SelectionMode>(7);  // no such mode
  EXPECT_THROW(SelectConsistent(bad, {}, demos, {1, 1, 1, 1, 1}), Error);
  bad = {};
  bad.num_selected = 0;
  EXPECT_FALSE(bad.Check().empty());
}

TEST(Selection, WigglyDemoIsRejectedOnVariedRoutes) {
  // Issue 14 part 3 in miniature (the report runs 12 routes x 25 seeds and 12 x 50 more): routes
  // A, B, C and 7 random routes x data seeds 1..8, all three modes. Demo 5 draws its wiggles
  // from a Poisson process (1.5/s, 25 mm peak, 3 Hz) conditioned on >= 3
  // (synth::kCh4Exp5MinWiggles); the plain process (min_wiggles 0, the generator before) left it
  // with no wiggle in 10% of the runs and one in 11%, and the demo then was not the inconsistent
  // one. Measured here: thesis 78, discrete 78, continuous 79 of 80 (plain process: 69, 71, 72
  // with the thesis mode's code words numbered as before, below). Before Baum-Welch kept the
  // variance of components holding under two frames (FeatureOptions::hmm,
  // min_variance_occupancy): thesis 71, continuous 74. Before the thesis mode numbered its code
  // words by the energy outside the window's main lobe (bins >= 3, selection.cc) instead of
  // bins >= 1: thesis 75.
  const SelectionMode modes[] = {SelectionMode::kThesis, SelectionMode::kDiscrete,
                                 SelectionMode::kContinuous};
  int runs = 0, rejected[3] = {0, 0, 0};
  for (int shape = 0; shape < 10; ++shape) {
    const auto via = synth::Ch4RouteShape(shape);
    for (int seed = 1; seed <= 8; ++seed) {
      ASSERT_GE(synth::Ch4Exp5Wiggles(seed, via), synth::kCh4Exp5MinWiggles);
      ClusterStageOptions co;
      co.random_seed = seed;
      co.ApplySeed();
      const auto demos = RunClusterStage(co, synth::Ch4Exp5DemosOnRoute(seed, via)).equalized;
      ++runs;
      for (int m = 0; m < 3; ++m) {
        SelectionOptions o;
        o.mode = modes[m];
        FeatureOptions f;
        f.vq.random_seed = seed;
        f.hmm.random_seed = seed;
        const SelectionResult r = SelectConsistent(o, f, demos, std::vector<int>(5, 1));
        const auto& c = r.clusters[0];
        for (size_t k = 0; k < c.members.size(); ++k) {
          rejected[m] += c.members[k] == 4 && !c.selected[k];
        }
      }
    }
  }
  ASSERT_EQ(runs, 80);
  // Bounds the conditioned generator meets and the plain one fails (212 of 240 in all);
  // the thesis and continuous bounds fail without the variance guard, the thesis bound also with
  // the code words numbered by the energy of bins >= 1 (75 of 80).
  EXPECT_GE(rejected[0] + rejected[1] + rejected[2], 0.94 * 3 * runs);
  EXPECT_GE(rejected[0], 0.96 * runs) << "thesis: " << rejected[0] << " of " << runs;
  EXPECT_GE(rejected[1], 0.95 * runs) << "discrete: " << rejected[1] << " of " << runs;
  EXPECT_GE(rejected[2], 0.95 * runs) << "continuous: " << rejected[2] << " of " << runs;
}

}  // namespace
}  // namespace pbdvr::traj
