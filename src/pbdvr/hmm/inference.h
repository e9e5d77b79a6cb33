#pragma once
// Inference on an HMM given per-step log emission likelihoods log b_j(o_t) (T x Q), so the
// same code serves Gaussian-mixture and discrete models.
// Forward/backward use Rabiner's scaling (appendix B; Rabiner 1989 sec. V.A): alpha is
// renormalised at every step and log P(O|lambda) = sum_t log c_t. Emissions enter as
// exp(log b - max_j log b) with the max added back to the log scale, so densities of any
// magnitude and sequences of any length (T = 5000 and more) neither underflow nor overflow.
// Viterbi works in log space.

#include <vector>

#include <Eigen/Core>

#include "pbdvr/hmm/model.h"

namespace pbdvr::hmm {

struct ForwardBackwardResult {
  double loglik = 0.0;     // log P(O | lambda); -inf when the sequence is impossible
  Eigen::MatrixXd gamma;   // T x Q, P(q_t = i | O)
  Eigen::MatrixXd xi_sum;  // Q x Q, sum_t P(q_t = i, q_t+1 = j | O)
};

// log P(O | lambda) by the scaled forward pass only.
double ForwardLogLikelihood(const Eigen::Ref<const Eigen::VectorXd>& prior,
                            const Eigen::Ref<const Eigen::MatrixXd>& transmat,
                            const Eigen::Ref<const Eigen::MatrixXd>& log_emissions);
// log P(O | lambda) from the scaled backward pass only (sum_i pi_i b_i(o_1) beta_1(i)); equals
// the forward value up to rounding: a check of both.
double BackwardLogLikelihood(const Eigen::Ref<const Eigen::VectorXd>& prior,
                             const Eigen::Ref<const Eigen::MatrixXd>& transmat,
                             const Eigen::Ref<const Eigen::MatrixXd>& log_emissions);
// Both passes plus the posteriors Baum-Welch needs. When loglik is -inf, gamma and xi_sum are
// zero.
ForwardBackwardResult ForwardBackward(const Eigen::Ref<const Eigen::VectorXd>& prior,
                                      const Eigen::Ref<const Eigen::MatrixXd>& transmat,
                                      const Eigen::Ref<const Eigen::MatrixXd>& log_emissions);

struct ViterbiResult {
  std::vector<int> states;  // most likely state path, one per time step
  double log_prob = 0.0;    // log P(O, path | lambda); -inf when no path is possible
};
ViterbiResult Viterbi(const Eigen::Ref<const Eigen::VectorXd>& prior,
                      const Eigen::Ref<const Eigen::MatrixXd>& transmat,
                      const Eigen::Ref<const Eigen::MatrixXd>& log_emissions);

// Model-level conveniences. Throw pbdvr::Error on empty sequences or wrong column counts.
double LogLikelihood(const GaussianMixtureHmm& model, const Eigen::Ref<const Eigen::MatrixXd>& obs);
double LogLikelihood(const DiscreteHmm& model, const Eigen::Ref<const Eigen::MatrixXi>& obs);
ViterbiResult Viterbi(const GaussianMixtureHmm& model,
                      const Eigen::Ref<const Eigen::MatrixXd>& obs);
ViterbiResult Viterbi(const DiscreteHmm& model, const Eigen::Ref<const Eigen::MatrixXi>& obs);

}  // namespace pbdvr::hmm
