#include "pbdvr/hmm/sample.h"

#include <cmath>

#include "pbdvr/core/error.h"

namespace pbdvr::hmm {
namespace {

int Draw(const Eigen::Ref<const Eigen::RowVectorXd>& p, Rng& rng) {
  const double u = rng.Uniform();
  double acc = 0.0;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    acc += p(i);
    if (u < acc) return static_cast<int>(i);
  }
  // Rounding left u above the last partial sum: the last state with mass.
  for (Eigen::Index i = p.size() - 1; i >= 0; --i) {
    if (p(i) > 0.0) return static_cast<int>(i);
  }
  return 0;
}

std::vector<int> DrawPath(const Eigen::VectorXd& prior, const Eigen::MatrixXd& transmat, int length,
                          Rng& rng) {
  if (length < 1) Fail("HMM sampling: length must be >= 1");
  std::vector<int> states(static_cast<size_t>(length));
  states[0] = Draw(prior.transpose(), rng);
  for (int t = 1; t < length; ++t) {
    states[static_cast<size_t>(t)] = Draw(transmat.row(states[static_cast<size_t>(t - 1)]), rng);
  }
  return states;
}

}  // namespace

GmmSample SampleGmmHmm(const GaussianMixtureHmm& model, int length, Rng& rng) {
  if (std::string why = model.Validate(); !why.empty()) Fail("HMM sampling: {}", why);
  GmmSample out;
  out.states = DrawPath(model.prior, model.transmat, length, rng);
  out.obs.resize(length, model.dim);
  for (int t = 0; t < length; ++t) {
    const int j = out.states[static_cast<size_t>(t)];
    const int c = Draw(model.weights.row(j), rng);
    for (int d = 0; d < model.dim; ++d) {
      out.obs(t, d) = rng.Normal(model.means[static_cast<size_t>(j)](c, d),
                                 std::sqrt(model.variances[static_cast<size_t>(j)](c, d)));
    }
  }
  return out;
}

DiscreteSample SampleDiscreteHmm(const DiscreteHmm& model, int length, Rng& rng) {
  if (std::string why = model.Validate(); !why.empty()) Fail("HMM sampling: {}", why);
  DiscreteSample out;
  out.states = DrawPath(model.prior, model.transmat, length, rng);
  out.obs.resize(length, model.num_streams());
  for (int t = 0; t < length; ++t) {
    for (int s = 0; s < model.num_streams(); ++s) {
      out.obs(t, s) = Draw(
          model.emissions[static_cast<size_t>(s)].row(out.states[static_cast<size_t>(t)]), rng);
    }
  }
  return out;
}

}  // namespace pbdvr::hmm
