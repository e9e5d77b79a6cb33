#include "pbdvr/hmm/inference.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/hmm/sample.h"
#include "test_models.h"

namespace pbdvr::hmm {
namespace {

using testing::RandomDiscrete;
using testing::RandomGmm;

// b_j(o) straight from eq. 4.5-4.6, in probability space (fine for tiny T).
double Density(const GaussianMixtureHmm& m, int j, const Eigen::RowVectorXd& o) {
  double b = 0.0;
  for (int c = 0; c < m.num_mixtures; ++c) {
    double g = m.weights(j, c);
    for (int k = 0; k < m.dim; ++k) {
      const double v = m.variances[j](c, k), d = o(k) - m.means[j](c, k);
      g *= std::exp(-0.5 * d * d / v) / std::sqrt(2 * std::numbers::pi * v);
    }
    b += g;
  }
  return b;
}

// All Q^T state paths: P(O) and the best path's probability and the posterior marginals.
struct BruteForce {
  double total = 0.0, best = -1.0;
  std::vector<int> best_path;
  Eigen::MatrixXd gamma;
};

template <class EmitFn>
BruteForce Enumerate(const Eigen::VectorXd& prior, const Eigen::MatrixXd& a, int t_len,
                     EmitFn emit) {
  const int q = static_cast<int>(prior.size());
  BruteForce bf;
  bf.gamma = Eigen::MatrixXd::Zero(t_len, q);
  std::vector<int> path(static_cast<size_t>(t_len), 0);
  long count = 1;
  for (int t = 0; t < t_len; ++t) count *= q;
  for (long code = 0; code < count; ++code) {
    long c = code;
    for (int t = 0; t < t_len; ++t) {
      path[static_cast<size_t>(t)] = static_cast<int>(c % q);
      c /= q;
    }
    double p = prior(path[0]) * emit(0, path[0]);
    for (int t = 1; t < t_len; ++t) p *= a(path[t - 1], path[t]) * emit(t, path[t]);
    bf.total += p;
    for (int t = 0; t < t_len; ++t) bf.gamma(t, path[static_cast<size_t>(t)]) += p;
    if (p > bf.best) {
      bf.best = p;
      bf.best_path = path;
    }
  }
  bf.gamma /= bf.total;
  return bf;
}

TEST(Forward, GmmEqualsBruteForceEnumeration) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    const GaussianMixtureHmm model = RandomGmm(3, 2, 2, seed);
    Rng rng(seed + 100);
    const Eigen::MatrixXd obs = SampleGmmHmm(model, 5, rng).obs;
    const BruteForce bf = Enumerate(model.prior, model.transmat, 5,
                                    [&](int t, int j) { return Density(model, j, obs.row(t)); });
    EXPECT_NEAR(LogLikelihood(model, obs), std::log(bf.total), 1e-10);
    const Eigen::MatrixXd log_b = model.LogEmissions(obs);
    EXPECT_NEAR(BackwardLogLikelihood(model.prior, model.transmat, log_b), std::log(bf.total),
                1e-10);
    const ForwardBackwardResult fb = ForwardBackward(model.prior, model.transmat, log_b);
    EXPECT_NEAR(fb.loglik, std::log(bf.total), 1e-10);
    EXPECT_LT((fb.gamma - bf.gamma).cwiseAbs().maxCoeff(), 1e-10);
    // Expected transitions sum to T-1.
    EXPECT_NEAR(fb.xi_sum.sum(), 4.0, 1e-10);
  }
}

TEST(Forward, DiscreteEqualsBruteForceEnumeration) {
  const DiscreteHmm model = RandomDiscrete(3, {4, 3}, 8);
  Rng rng(9);
  const Eigen::MatrixXi obs = SampleDiscreteHmm(model, 5, rng).obs;
  const BruteForce bf = Enumerate(model.prior, model.transmat, 5, [&](int t, int j) {
    return model.emissions[0](j, obs(t, 0)) * model.emissions[1](j, obs(t, 1));
  });
  EXPECT_NEAR(LogLikelihood(model, obs), std::log(bf.total), 1e-12);
}

TEST(Viterbi, EqualsBruteForce) {
  for (uint64_t seed : {4u, 5u, 6u, 7u}) {
    const GaussianMixtureHmm model = RandomGmm(3, 2, 2, seed);
    Rng rng(seed + 7);
    const Eigen::MatrixXd obs = SampleGmmHmm(model, 5, rng).obs;
    const BruteForce bf = Enumerate(model.prior, model.transmat, 5,
                                    [&](int t, int j) { return Density(model, j, obs.row(t)); });
    const ViterbiResult v = Viterbi(model, obs);
    EXPECT_EQ(v.states, bf.best_path);
    EXPECT_NEAR(v.log_prob, std::log(bf.best), 1e-10);
  }
  const DiscreteHmm d = RandomDiscrete(3, {3}, 1);
  Rng rng(2);
  const Eigen::MatrixXi obs = SampleDiscreteHmm(d, 5, rng).obs;
  const BruteForce bf =
      Enumerate(d.prior, d.transmat, 5, [&](int t, int j) { return d.emissions[0](j, obs(t, 0)); });
  EXPECT_EQ(Viterbi(d, obs).states, bf.best_path);
}

TEST(Forward, LongSequencesDoNotUnderflow) {
  const GaussianMixtureHmm model = RandomGmm(4, 2, 3, 21);
  Rng rng(22);
  const Eigen::MatrixXd obs = SampleGmmHmm(model, 5000, rng).obs;
  const Eigen::MatrixXd log_b = model.LogEmissions(obs);
  const double f = ForwardLogLikelihood(model.prior, model.transmat, log_b);
  const double b = BackwardLogLikelihood(model.prior, model.transmat, log_b);
  ASSERT_TRUE(std::isfinite(f));
  EXPECT_LT(f, -1000.0);  // far below what a double could hold as a probability
  EXPECT_NEAR(f, b, 1e-8 * std::abs(f));
  const ViterbiResult v = Viterbi(model, obs);
  EXPECT_TRUE(std::isfinite(v.log_prob));
  EXPECT_LE(v.log_prob, f);
  // Far-away observations (densities ~ exp(-1e6)) still give a finite likelihood.
  const Eigen::MatrixXd far = Eigen::MatrixXd::Constant(10, 3, 1000.0);
  EXPECT_TRUE(std::isfinite(LogLikelihood(model, far)));
}

TEST(Forward, ImpossibleSequenceIsMinusInfinity) {
  DiscreteHmm d = RandomDiscrete(2, {2}, 3);
  d.emissions[0] << 1.0, 0.0, 1.0, 0.0;  // symbol 1 never emitted
  Eigen::MatrixXi obs(3, 1);
  obs << 0, 1, 0;
  EXPECT_EQ(LogLikelihood(d, obs), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(Viterbi(d, obs).log_prob, -std::numeric_limits<double>::infinity());
  const ForwardBackwardResult fb = ForwardBackward(d.prior, d.transmat, d.LogEmissions(obs));
  EXPECT_EQ(fb.gamma.sum(), 0.0);
}

TEST(Inference, BadInput) {
  const GaussianMixtureHmm model = RandomGmm(3, 2, 2, 1);
  EXPECT_THROW(LogLikelihood(model, Eigen::MatrixXd(0, 2)), Error);
  EXPECT_THROW(LogLikelihood(model, Eigen::MatrixXd::Zero(4, 3)), Error);
  const DiscreteHmm d = RandomDiscrete(3, {3}, 1);
  Eigen::MatrixXi out_of_range = Eigen::MatrixXi::Constant(2, 1, 3);
  EXPECT_THROW(LogLikelihood(d, out_of_range), Error);
}

}  // namespace
}  // namespace pbdvr::hmm
