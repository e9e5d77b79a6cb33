#include "pbdvr/hmm/train.h"

#include <cmath>
#include <limits>
#include <numeric>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/core/random.h"
#include "pbdvr/hmm/inference.h"
#include "pbdvr/hmm/init.h"
#include "pbdvr/hmm/sample.h"
#include "test_models.h"

namespace pbdvr::hmm {
namespace {

void ExpectNonDecreasing(const std::vector<double>& h) {
  ASSERT_GE(h.size(), 2u);
  for (size_t i = 1; i < h.size(); ++i) {
    EXPECT_GE(h[i], h[i - 1] - 1e-9 * std::abs(h[i - 1])) << "iteration " << i;
  }
}

// A 3-state left-right model with well-separated 2-D means, M = 1.
GaussianMixtureHmm KnownLeftRight() {
  GaussianMixtureHmm m;
  m.num_states = 3;
  m.num_mixtures = 1;
  m.dim = 2;
  m.prior = Eigen::Vector3d(1, 0, 0);
  m.transmat.resize(3, 3);
  m.transmat << 0.9, 0.1, 0, 0, 0.9, 0.1, 0, 0, 1;
  m.weights = Eigen::MatrixXd::Ones(3, 1);
  const double mu[3][2] = {{0, 0}, {6, -3}, {12, 3}};
  for (int j = 0; j < 3; ++j) {
    m.means.push_back(Eigen::RowVector2d(mu[j][0], mu[j][1]));
    m.variances.push_back(Eigen::RowVector2d(1.0, 0.5));
  }
  return m;
}

TEST(BaumWelch, RecoversAKnownLeftRightModel) {
  const GaussianMixtureHmm truth = KnownLeftRight();
  Rng rng(17);
  std::vector<Eigen::MatrixXd> seqs;
  // The transition frequencies of the sampled state paths: what an ideal estimator recovers.
  Eigen::Matrix3d counts = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 30; ++k) {
    const GmmSample s = SampleGmmHmm(truth, 40, rng);
    seqs.push_back(s.obs);
    for (int t = 1; t < 40; ++t) counts(s.states[t - 1], s.states[t]) += 1.0;
  }
  HmmTrainOptions opt;
  opt.num_states = 3;
  opt.num_mixtures = 1;
  opt.max_iterations = 100;
  opt.tolerance = 1e-7;
  const GmmTrainResult r = TrainGmmHmm(opt, seqs);
  ExpectNonDecreasing(r.loglik_history);
  EXPECT_EQ(r.loglik_history.size(), static_cast<size_t>(r.iterations) + 1);
  // Left-right: the state order is fixed by the topology, so no permutation is needed.
  for (int j = 0; j < 3; ++j) {
    EXPECT_LT((r.model.means[j] - truth.means[j]).norm(), 0.15) << j;
    EXPECT_LT((r.model.variances[j] - truth.variances[j]).cwiseAbs().maxCoeff(), 0.2) << j;
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(r.model.transmat(i, i), counts(i, i) / counts.row(i).sum(), 0.02) << i;
  }
  EXPECT_EQ(r.model.transmat(0, 2), 0.0);  // the topology's zeros stay zero
  EXPECT_EQ(r.model.transmat(2, 0), 0.0);
  EXPECT_TRUE(r.model.Validate().empty()) << r.model.Validate();
  // The trained model explains the data at least as well as the truth (up to noise).
  double truth_ll = 0.0;
  for (const auto& s : seqs) truth_ll += LogLikelihood(truth, s);
  EXPECT_GT(r.loglik_history.back(), truth_ll - 1.0);
}

TEST(BaumWelch, NeverLowersTheLikelihood) {
  for (Topology topology : {Topology::kLeftRight, Topology::kErgodic}) {
    const GaussianMixtureHmm truth = testing::RandomGmm(4, 2, 3, 31);
    Rng rng(32);
    std::vector<Eigen::MatrixXd> seqs;
    for (int k = 0; k < 12; ++k) seqs.push_back(SampleGmmHmm(truth, 30 + k, rng).obs);
    HmmTrainOptions opt;
    opt.num_states = 5;
    opt.num_mixtures = 2;
    opt.topology = topology;
    opt.max_iterations = 30;
    opt.tolerance = 0.0;  // run every iteration
    const GmmTrainResult r = TrainGmmHmm(opt, seqs);
    EXPECT_EQ(r.iterations, 30);
    EXPECT_EQ(r.status, TrainStatus::kMaxIterations);
    ExpectNonDecreasing(r.loglik_history);
    // The history is the likelihood of the returned model.
    double ll = 0.0;
    for (const auto& s : seqs) ll += LogLikelihood(r.model, s);
    EXPECT_NEAR(ll, r.loglik_history.back(), 1e-8 * std::abs(ll));
  }
}

TEST(BaumWelch, DiscreteNeverLowersAndRecovers) {
  // Two streams; states emit mostly their own symbols.
  DiscreteHmm truth;
  truth.num_states = 3;
  truth.num_symbols = {3, 4};
  truth.prior = Eigen::Vector3d(1, 0, 0);
  truth.transmat.resize(3, 3);
  truth.transmat << 0.8, 0.2, 0, 0, 0.8, 0.2, 0, 0, 1;
  Eigen::MatrixXd e0(3, 3), e1(3, 4);
  e0 << 0.9, 0.05, 0.05, 0.05, 0.9, 0.05, 0.05, 0.05, 0.9;
  e1 << 0.7, 0.1, 0.1, 0.1, 0.1, 0.1, 0.7, 0.1, 0.1, 0.1, 0.1, 0.7;
  truth.emissions = {e0, e1};
  Rng rng(5);
  std::vector<Eigen::MatrixXi> seqs;
  for (int k = 0; k < 40; ++k) seqs.push_back(SampleDiscreteHmm(truth, 30, rng).obs);
  HmmTrainOptions opt;
  opt.num_states = 3;
  opt.probability_floor = 0.0;
  opt.max_iterations = 60;
  opt.tolerance = 1e-8;
  const DiscreteTrainResult r = TrainDiscreteHmm(opt, seqs, {3, 4});
  ExpectNonDecreasing(r.loglik_history);
  EXPECT_LT((r.model.emissions[0] - e0).cwiseAbs().maxCoeff(), 0.08);
  EXPECT_LT((r.model.emissions[1] - e1).cwiseAbs().maxCoeff(), 0.1);
  // Default floor: no zero probability left.
  opt.probability_floor = 1e-5;
  const DiscreteTrainResult f = TrainDiscreteHmm(opt, seqs);
  EXPECT_GE(f.model.emissions[1].minCoeff(), 1e-5 * 0.99);
  EXPECT_EQ(f.model.num_symbols, (std::vector<int>{3, 4}));
}

TEST(BaumWelch, ConvergesAndIsDeterministic) {
  const GaussianMixtureHmm truth = KnownLeftRight();
  Rng rng(3);
  std::vector<Eigen::MatrixXd> seqs;
  for (int k = 0; k < 12; ++k) seqs.push_back(SampleGmmHmm(truth, 30, rng).obs);
  HmmTrainOptions opt;  // thesis defaults Q = 10, M = 2
  const GmmTrainResult a = TrainGmmHmm(opt, seqs);
  const GmmTrainResult b = TrainGmmHmm(opt, seqs);
  EXPECT_EQ(a.loglik_history, b.loglik_history);
  EXPECT_EQ(a.model.means[4], b.model.means[4]);
  EXPECT_EQ(a.status, TrainStatus::kConverged);
  EXPECT_LT(a.iterations, opt.max_iterations);
  ExpectNonDecreasing(a.loglik_history);
  EXPECT_FALSE(a.summary.empty());
}

TEST(BaumWelch, VarianceFloorHoldsOnConstantData) {
  // Identical sequences of a constant signal: the variance collapses onto the floor.
  std::vector<Eigen::MatrixXd> seqs(3, Eigen::MatrixXd::Constant(20, 2, 5.0));
  HmmTrainOptions opt;
  opt.num_states = 4;
  const GmmTrainResult r = TrainGmmHmm(opt, seqs);
  for (const auto& v : r.model.variances) EXPECT_GE(v.minCoeff(), opt.variance_floor);
  EXPECT_TRUE(std::isfinite(r.loglik_history.back()));
  EXPECT_TRUE(r.model.Validate().empty());
}

TEST(BaumWelch, AOneFrameComponentKeepsItsVarianceUnderTheOccupancyGuard) {
  // One state, two components: 49 frames near 0 and one frame at 20 that component 1 alone
  // explains. Plain ML shrinks component 1 onto its one frame (down to the variance floor);
  // with min_variance_occupancy = 2 it keeps its variance and only its mean moves, while
  // component 0 gets the ML variance of its frames (checked by brute force).
  Rng rng(7);
  std::vector<Eigen::MatrixXd> seqs(5, Eigen::MatrixXd(10, 1));
  std::vector<double> inliers;
  for (auto& s : seqs) {
    for (int t = 0; t < 10; ++t) {
      s(t, 0) = rng.Normal(0.0, 1.0);
      inliers.push_back(s(t, 0));
    }
  }
  seqs[4](5, 0) = 20.0;
  inliers.erase(inliers.begin() + 45);
  GaussianMixtureHmm m;
  m.num_states = 1;
  m.num_mixtures = 2;
  m.dim = 1;
  m.prior = Eigen::VectorXd::Ones(1);
  m.transmat = Eigen::MatrixXd::Ones(1, 1);
  m.weights = Eigen::RowVector2d(0.98, 0.02);
  m.means = {Eigen::Vector2d(0.0, 19.0)};
  m.variances = {Eigen::Vector2d(1.0, 4.0)};
  HmmTrainOptions opt;
  opt.num_states = 1;
  opt.num_mixtures = 2;
  const GmmTrainResult plain = RefineGmmHmm(opt, m, seqs);
  opt.min_variance_occupancy = 2.0;
  const GmmTrainResult guarded = RefineGmmHmm(opt, m, seqs);
  ExpectNonDecreasing(plain.loglik_history);
  ExpectNonDecreasing(guarded.loglik_history);
  EXPECT_LT(plain.model.variances[0](1, 0), 0.1);
  EXPECT_DOUBLE_EQ(guarded.model.variances[0](1, 0), 4.0);
  EXPECT_NEAR(guarded.model.means[0](1, 0), 20.0, 1e-6);
  const double mean = std::accumulate(inliers.begin(), inliers.end(), 0.0) / inliers.size();
  double var = 0.0;
  for (double x : inliers) var += (x - mean) * (x - mean) / inliers.size();
  EXPECT_NEAR(guarded.model.means[0](0, 0), mean, 1e-6);
  EXPECT_NEAR(guarded.model.variances[0](0, 0), var, 1e-6 * var);
  opt.min_variance_occupancy = -1.0;
  EXPECT_FALSE(opt.Check().empty());
}

TEST(BaumWelch, BadInput) {
  HmmTrainOptions opt;  // Q = 10
  EXPECT_THROW(TrainGmmHmm(opt, {}), Error);
  EXPECT_THROW(TrainGmmHmm(opt, {Eigen::MatrixXd::Random(9, 3)}), Error);  // fewer than Q
  Eigen::MatrixXd nan = Eigen::MatrixXd::Random(20, 3);
  nan(4, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TrainGmmHmm(opt, {nan}), Error);
  EXPECT_THROW(TrainGmmHmm(opt, {Eigen::MatrixXd::Random(20, 3), Eigen::MatrixXd::Random(20, 2)}),
               Error);
  EXPECT_THROW(TrainDiscreteHmm(opt, {Eigen::MatrixXi::Constant(20, 1, -1)}), Error);
  opt.topology = static_cast<Topology>(7);  // outside the enum
  EXPECT_FALSE(opt.Check().empty());
  EXPECT_THROW(TrainGmmHmm(opt, {Eigen::MatrixXd::Random(20, 3)}), Error);
  try {
    HmmTrainOptions o;
    TrainGmmHmm(o, {Eigen::MatrixXd::Random(20, 3), Eigen::MatrixXd::Random(5, 3)});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sequence 1 has 5 frames"), std::string::npos) << e.what();
  }
}

TEST(Topology, InitialMatrices) {
  const Eigen::MatrixXd a = InitialTransmat(Topology::kLeftRight, 4, 2, 5.0);
  EXPECT_NEAR(a(0, 0), 0.8, 1e-12);
  EXPECT_NEAR(a(0, 1), 0.1, 1e-12);
  EXPECT_NEAR(a(0, 2), 0.1, 1e-12);
  EXPECT_EQ(a(0, 3), 0.0);
  EXPECT_NEAR(a(2, 3), 0.2, 1e-12);
  EXPECT_EQ(a(3, 3), 1.0);
  EXPECT_EQ(a(1, 0), 0.0);
  const Eigen::MatrixXd e = InitialTransmat(Topology::kErgodic, 3, 1, 2.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(e.row(i).sum(), 1.0, 1e-12);
  EXPECT_GT(e.minCoeff(), 0.0);
  EXPECT_EQ(FromName("ergodic", kTopologyNames), Topology::kErgodic);
  EXPECT_EQ(FromName("x", kTopologyNames), std::nullopt);
}

// Issue 14 data: 12 sequences of 40 to 400 frames drawn from a known Q = 10, M = 2, D = 3
// left-right model (long sequences spend most frames in the absorbing last state, which an
// even split of every sequence over the states badly misplaces).
std::vector<Eigen::MatrixXd> DrawSet(const GaussianMixtureHmm& truth, int count, Rng& rng) {
  std::vector<Eigen::MatrixXd> seqs;
  for (int k = 0; k < count; ++k) {
    seqs.push_back(SampleGmmHmm(truth, static_cast<int>(rng.UniformInt(40, 400)), rng).obs);
  }
  return seqs;
}

double PerFrame(const GaussianMixtureHmm& model, const std::vector<Eigen::MatrixXd>& seqs) {
  double ll = 0.0, frames = 0.0;
  for (const auto& s : seqs) {
    ll += LogLikelihood(model, s);
    frames += static_cast<double>(s.rows());
  }
  return ll / frames;
}

TEST(BaumWelch, HeldOutLikelihoodNearTheGeneratingModel) {
  // Issue 14 part 2, seeds 1 to 10 (default options: thesis Q = 10, M = 2, 2 starts, 6
  // split-and-merge moves). The goal is 2% of the generating model's held-out log-likelihood per
  // frame. Measured here: mean gap 1.30%, worst 1.85% (seed 7). Before the moves (4 starts):
  // mean 1.55%, worst 2.45% (seed 4; 3 seeds above 2%); before the change-point start: mean
  // 2.00%, worst 3.31%. Baum-Welch started from the generating model itself reaches a mean gap of
  // 1.00% (worst 1.25%): that much is the overfitting of 12 sequences.
  // The seeds train in parallel (each trains the same whatever the thread count), the checks
  // follow on this thread.
  const HmmTrainOptions opt;
  std::vector<GmmTrainResult> runs(10);
  std::vector<double> ours(10), best(10);
  ParallelFor(10, [&](size_t i) {
    const uint64_t seed = i + 1;
    const GaussianMixtureHmm truth = testing::RandomLeftRightGmm(10, 2, 3, seed);
    Rng rng(100 + seed);
    const auto train = DrawSet(truth, 12, rng), held_out = DrawSet(truth, 12, rng);
    HmmTrainOptions o = opt;
    o.random_seed = seed;
    runs[i] = TrainGmmHmm(o, train);
    ours[i] = PerFrame(runs[i].model, held_out);
    best[i] = PerFrame(truth, held_out);
  });
  double total_gap = 0.0;
  for (size_t i = 0; i < 10; ++i) {
    const int seed = static_cast<int>(i) + 1;
    const GmmTrainResult& r = runs[i];
    ExpectNonDecreasing(r.loglik_history);
    const double gap = (best[i] - ours[i]) / std::abs(best[i]);
    total_gap += gap;
    EXPECT_LT(gap, 0.02) << "seed " << seed << ": " << ours[i] << " vs " << best[i];
    // The kept run is at least the best of the starts and not below the segmental k-means start.
    EXPECT_GE(r.loglik_history.back(), r.start_loglik) << "seed " << seed;
    ASSERT_EQ(r.final_loglik_per_start.size(), static_cast<size_t>(opt.restarts));
    for (double f : r.final_loglik_per_start) EXPECT_LE(f, r.loglik_history.back());
    EXPECT_LE(r.iterations, opt.max_iterations);
  }
  EXPECT_LT(total_gap / 10.0, 0.014);
}

TEST(BaumWelch, SplitAndMergeHelpOnAnErgodicModel) {
  // A differently shaped family: 5-state ergodic models with overlapping random means
  // (testing::RandomGmm), 12 sequences of 40-200 frames, seeds 1-4. Measured held-out gaps with
  // the default options (2 starts, 6 moves): 1.56, 2.85, 1.23, 1.38% (mean 1.75%); without the
  // moves (split_merge = 0): 2.60, 4.10, 1.23, 1.34% (mean 2.32%); 4 starts without moves (the
  // defaults before): mean 1.82%, worst 2.52%. Baum-Welch from the generating model: 0.4-0.7%.
  double total_gap = 0.0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const GaussianMixtureHmm truth = testing::RandomGmm(5, 2, 3, seed);
    Rng rng(100 + seed);
    std::vector<Eigen::MatrixXd> train, held_out;
    for (auto* set : {&train, &held_out}) {
      for (int k = 0; k < 12; ++k) {
        set->push_back(SampleGmmHmm(truth, static_cast<int>(rng.UniformInt(40, 200)), rng).obs);
      }
    }
    HmmTrainOptions opt;
    opt.num_states = 5;
    opt.topology = Topology::kErgodic;
    opt.random_seed = seed;
    const GmmTrainResult r = TrainGmmHmm(opt, train);
    ExpectNonDecreasing(r.loglik_history);
    const double best = PerFrame(truth, held_out);
    const double gap = (best - PerFrame(r.model, held_out)) / std::abs(best);
    total_gap += gap;
    EXPECT_LT(gap, 0.03) << "seed " << seed;
    for (double f : r.final_loglik_per_start) EXPECT_LE(f, r.loglik_history.back());
  }
  EXPECT_LT(total_gap / 4.0, 0.0185);
}

TEST(BaumWelch, StartsGiveTheSameBytesForAnyThreadCount) {
  const GaussianMixtureHmm truth = testing::RandomLeftRightGmm(6, 2, 3, 4);
  Rng rng(9);
  const auto seqs = DrawSet(truth, 6, rng);
  HmmTrainOptions opt;
  opt.num_states = 6;
  opt.restarts = 3;
  opt.random_seed = 11;
  std::vector<GmmTrainResult> runs;
  for (int threads : {1, 2, 3}) {
    SetDefaultThreads(threads);
    runs.push_back(TrainGmmHmm(opt, seqs));
  }
  SetDefaultThreads(0);
  for (size_t k = 1; k < runs.size(); ++k) {
    EXPECT_EQ(runs[k].loglik_history, runs[0].loglik_history);
    EXPECT_EQ(runs[k].final_loglik_per_start, runs[0].final_loglik_per_start);
    EXPECT_EQ(runs[k].model.transmat, runs[0].model.transmat);
    for (int j = 0; j < 6; ++j) {
      EXPECT_EQ(runs[k].model.means[j], runs[0].model.means[j]);
      EXPECT_EQ(runs[k].model.variances[j], runs[0].model.variances[j]);
    }
  }
  // Start 0 does not depend on how many other starts there are.
  opt.restarts = 1;
  const GmmTrainResult one = TrainGmmHmm(opt, seqs);
  EXPECT_EQ(one.final_loglik_per_start[0], runs[0].final_loglik_per_start[0]);
  opt.split_merge = 0;
  const GmmTrainResult plain = TrainGmmHmm(opt, seqs);
  EXPECT_EQ(plain.loglik_history.back(), runs[0].final_loglik_per_start[0]);
  EXPECT_EQ(plain.moves, 0);
  EXPECT_GE(one.loglik_history.back(), plain.loglik_history.back());
  EXPECT_GE(runs[0].loglik_history.back(), plain.loglik_history.back());
}

TEST(Init, SegmentTransmatCountsDurations) {
  // Two sequences over 3 states: state 0 for 4 then 2 frames, state 1 for 2 and 6, state 2 for
  // 2 and 0. Counts: 0->0: 3 + 1, 0->1: 2, 1->1: 1 + 5, 1->2: 1, 2->2: 1.
  const internal::Segmentation seg = {{0, 0, 0, 0, 1, 1, 2, 2}, {0, 0, 1, 1, 1, 1, 1, 1}};
  const Eigen::MatrixXd a = internal::SegmentTransmat(Topology::kLeftRight, 3, 1, seg);
  // Plus one pseudo-transition spread as InitialTransmat with d = 16 / 2 / 3 frames.
  const Eigen::MatrixXd p = InitialTransmat(Topology::kLeftRight, 3, 1, 16.0 / 6.0);
  EXPECT_NEAR(a(0, 0), (4.0 + p(0, 0)) / 7.0, 1e-12);
  EXPECT_NEAR(a(0, 1), (2.0 + p(0, 1)) / 7.0, 1e-12);
  EXPECT_NEAR(a(1, 1), (6.0 + p(1, 1)) / 8.0, 1e-12);
  EXPECT_NEAR(a(1, 2), (1.0 + p(1, 2)) / 8.0, 1e-12);
  EXPECT_EQ(a(2, 2), 1.0);
  EXPECT_EQ(a(0, 2), 0.0);
  EXPECT_EQ(a(1, 0), 0.0);
}

TEST(Init, SplitMergeJoinsTheAlikeAndCutsTheMixed) {
  // 1-D, 3 states: states 0 and 1 hold the same level (0), state 2 holds two levels (5, then 9)
  // in each sequence. The best move merges 0 and 1 and cuts 2 where its level changes.
  Eigen::MatrixXd x(12, 1);
  x << 0.1, -0.1, 0.0, 0.1, -0.1, 0.0, 5.0, 5.1, 4.9, 9.0, 9.1, 8.9;
  const internal::Segmentation seg = {{0, 0, 0, 1, 1, 1, 2, 2, 2, 2, 2, 2}};
  const auto moved =
      internal::SplitMerge({x}, seg, 3, Topology::kLeftRight, Eigen::RowVectorXd::Ones(1), 0);
  ASSERT_TRUE(moved.has_value());
  EXPECT_EQ((*moved)[0], (std::vector<int>{0, 0, 0, 0, 0, 0, 1, 1, 1, 2, 2, 2}));
  // Left-right moves merge neighbours only: (0,1) split 2 and (1,2) split 0; no third.
  EXPECT_TRUE(
      internal::SplitMerge({x}, seg, 3, Topology::kLeftRight, Eigen::RowVectorXd::Ones(1), 1)
          .has_value());
  EXPECT_FALSE(
      internal::SplitMerge({x}, seg, 3, Topology::kLeftRight, Eigen::RowVectorXd::Ones(1), 2)
          .has_value());
  EXPECT_FALSE(internal::SplitMerge({x}, {{0, 0, 1, 1}}, 2, Topology::kLeftRight,
                                    Eigen::RowVectorXd::Ones(1), 0)
                   .has_value());
}

// Least total squared deviation from the run means over every way to cut `x` into q runs.
double BruteForceCost(const Eigen::VectorXd& x, int q, Eigen::Index from = 0) {
  const auto run_cost = [&](Eigen::Index a, Eigen::Index b) {
    const Eigen::VectorXd r = x.segment(a, b - a);
    return (r.array() - r.mean()).square().sum();
  };
  if (q == 1) return run_cost(from, x.size());
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index end = from + 1; end + (q - 1) <= x.size(); ++end) {
    best = std::min(best, run_cost(from, end) + BruteForceCost(x, q - 1, end));
  }
  return best;
}

TEST(Init, ChangePointSegmentationIsTheBestPiecewiseConstantFit) {
  Rng rng(21);
  for (int rep = 0; rep < 10; ++rep) {
    const int q = 2 + rep % 3;
    Eigen::MatrixXd x(14 + rep, 1);
    for (Eigen::Index t = 0; t < x.rows(); ++t)
      x(t, 0) = rng.Normal(0.0, 1.0) + (t > 6 ? 3.0 : 0.0);
    const internal::Segmentation seg =
        internal::ChangePointSegmentation({x}, q, Eigen::RowVectorXd::Ones(1));
    ASSERT_EQ(seg.size(), 1u);
    ASSERT_EQ(seg[0].size(), static_cast<size_t>(x.rows()));
    EXPECT_EQ(seg[0].front(), 0);
    EXPECT_EQ(seg[0].back(), q - 1);
    double cost = 0.0;
    for (int j = 0; j < q; ++j) {
      std::vector<double> run;
      for (size_t t = 0; t < seg[0].size(); ++t) {
        if (t > 0) {
          EXPECT_TRUE(seg[0][t] == seg[0][t - 1] || seg[0][t] == seg[0][t - 1] + 1);
        }
        if (seg[0][t] == j) run.push_back(x(static_cast<Eigen::Index>(t), 0));
      }
      ASSERT_FALSE(run.empty()) << "state " << j;
      const double mean = std::accumulate(run.begin(), run.end(), 0.0) / run.size();
      for (double v : run) cost += (v - mean) * (v - mean);
    }
    EXPECT_NEAR(cost, BruteForceCost(x.col(0), q), 1e-9) << "rep " << rep;
  }
  // A rest at the end (most frames) takes one state; the moving start gets the others.
  Eigen::MatrixXd ramp(100, 2);
  for (Eigen::Index t = 0; t < 100; ++t) {
    ramp(t, 0) = static_cast<double>(std::min<Eigen::Index>(t, 20));
    ramp(t, 1) = 0.0;
  }
  const internal::Segmentation seg =
      internal::ChangePointSegmentation({ramp}, 5, Eigen::RowVectorXd::Ones(2));
  EXPECT_EQ(seg[0][20], 4);
  EXPECT_LT(seg[0][15], 4);
  // Long sequences are cut on a coarser grid of candidate boundaries, still one run per state.
  const Eigen::MatrixXd long_seq = Eigen::MatrixXd::Random(4500, 1);
  const internal::Segmentation coarse =
      internal::ChangePointSegmentation({long_seq}, 10, Eigen::RowVectorXd::Ones(1));
  EXPECT_EQ(coarse[0].front(), 0);
  EXPECT_EQ(coarse[0].back(), 9);
  for (size_t t = 1; t < coarse[0].size(); ++t) {
    EXPECT_LE(coarse[0][t] - coarse[0][t - 1], 1);
    EXPECT_GE(coarse[0][t], coarse[0][t - 1]);
  }
}

TEST(Init, RandomSegmentationsVisitEveryStateInOrder) {
  std::vector<Eigen::MatrixXd> seqs = {Eigen::MatrixXd::Zero(10, 1), Eigen::MatrixXd::Zero(57, 1)};
  Rng rng(3);
  for (int rep = 0; rep < 20; ++rep) {
    const internal::Segmentation seg = internal::RandomSegmentation(seqs, 10, rng);
    ASSERT_EQ(seg.size(), 2u);
    for (size_t k = 0; k < 2; ++k) {
      ASSERT_EQ(seg[k].size(), static_cast<size_t>(seqs[k].rows()));
      EXPECT_EQ(seg[k].front(), 0);
      EXPECT_EQ(seg[k].back(), 9);
      for (size_t t = 1; t < seg[k].size(); ++t) {
        const int step = seg[k][t] - seg[k][t - 1];
        EXPECT_TRUE(step == 0 || step == 1);
      }
    }
  }
}

}  // namespace
}  // namespace pbdvr::hmm
