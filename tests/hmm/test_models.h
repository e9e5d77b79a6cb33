#pragma once
// Small random models shared by the HMM tests.

#include <cmath>

#include "pbdvr/core/random.h"
#include "pbdvr/hmm/model.h"

namespace pbdvr::hmm::testing {

inline Eigen::RowVectorXd RandomStochastic(int n, Rng& rng) {
  Eigen::RowVectorXd p(n);
  for (int i = 0; i < n; ++i) p(i) = 0.1 + rng.Uniform();
  return p / p.sum();
}

inline GaussianMixtureHmm RandomGmm(int q, int m, int d, uint64_t seed) {
  Rng rng(seed);
  GaussianMixtureHmm model;
  model.num_states = q;
  model.num_mixtures = m;
  model.dim = d;
  model.prior = RandomStochastic(q, rng).transpose();
  model.transmat.resize(q, q);
  model.weights.resize(q, m);
  for (int i = 0; i < q; ++i) {
    model.transmat.row(i) = RandomStochastic(q, rng);
    model.weights.row(i) = RandomStochastic(m, rng);
    Eigen::MatrixXd mu(m, d), var(m, d);
    for (int c = 0; c < m; ++c) {
      for (int k = 0; k < d; ++k) {
        mu(c, k) = rng.Normal(0.0, 2.0);
        var(c, k) = 0.3 + rng.Uniform();
      }
    }
    model.means.push_back(mu);
    model.variances.push_back(var);
  }
  return model;
}

// A Bakis model as in issue 14, shaped like a demonstrated motion: state j's components sit
// around a point that moves on by about one unit per state (so states are identifiable but
// neighbours overlap), components N(0, 1) off that point, variances in [0.3, 1.3] per
// dimension; start in state 0, stay probabilities in [0.7, 0.9] (mean durations 3-10 frames),
// the last state absorbing.
inline GaussianMixtureHmm RandomLeftRightGmm(int q, int m, int d, uint64_t seed) {
  GaussianMixtureHmm model = RandomGmm(q, m, d, seed);
  Rng rng(seed ^ 0x5eedu);
  model.prior = Eigen::VectorXd::Zero(q);
  model.prior(0) = 1.0;
  model.transmat = Eigen::MatrixXd::Zero(q, q);
  Eigen::RowVectorXd step(d);
  for (int k = 0; k < d; ++k) step(k) = rng.Normal();
  step /= step.norm();
  for (int i = 0; i < q; ++i) {
    for (int c = 0; c < m; ++c) {
      for (int k = 0; k < d; ++k) model.means[i](c, k) = i * step(k) + rng.Normal();
    }
    if (i + 1 < q) {
      model.transmat(i, i) = rng.Uniform(0.7, 0.9);
      model.transmat(i, i + 1) = 1.0 - model.transmat(i, i);
    }
  }
  model.transmat(q - 1, q - 1) = 1.0;
  return model;
}

inline DiscreteHmm RandomDiscrete(int q, std::vector<int> symbols, uint64_t seed) {
  Rng rng(seed);
  DiscreteHmm model;
  model.num_states = q;
  model.num_symbols = symbols;
  model.prior = RandomStochastic(q, rng).transpose();
  model.transmat.resize(q, q);
  for (int i = 0; i < q; ++i) model.transmat.row(i) = RandomStochastic(q, rng);
  for (int l : symbols) {
    Eigen::MatrixXd e(q, l);
    for (int i = 0; i < q; ++i) e.row(i) = RandomStochastic(l, rng);
    model.emissions.push_back(e);
  }
  return model;
}

}  // namespace pbdvr::hmm::testing
