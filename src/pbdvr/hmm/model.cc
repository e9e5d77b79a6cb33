#include "pbdvr/hmm/model.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "pbdvr/core/error.h"

namespace pbdvr::hmm {
namespace {

constexpr double kStochasticTolerance = 1e-6;

std::string CheckStochasticRow(const Eigen::Ref<const Eigen::RowVectorXd>& row,
                               const std::string& name) {
  if (!row.allFinite()) return name + " holds a non-finite value";
  if ((row.array() < 0.0).any()) return name + " holds a negative probability";
  const double sum = row.sum();
  if (std::abs(sum - 1.0) > kStochasticTolerance) {
    return fmt::format("{} sums to {:.9g}, not 1", name, sum);
  }
  return {};
}

std::string CheckCommon(int q, const Eigen::VectorXd& prior, const Eigen::MatrixXd& transmat) {
  if (q < 1) return "states must be >= 1";
  if (prior.size() != q) return fmt::format("prior has {} entries, expected {}", prior.size(), q);
  if (transmat.rows() != q || transmat.cols() != q) {
    return fmt::format("transmat is {}x{}, expected {}x{}", transmat.rows(), transmat.cols(), q, q);
  }
  if (std::string why = CheckStochasticRow(prior.transpose(), "prior"); !why.empty()) return why;
  for (int i = 0; i < q; ++i) {
    if (std::string why = CheckStochasticRow(transmat.row(i), fmt::format("transmat[{}]", i));
        !why.empty()) {
      return why;
    }
  }
  return {};
}

}  // namespace

std::string GaussianMixtureHmm::Validate() const {
  if (std::string why = CheckCommon(num_states, prior, transmat); !why.empty()) return why;
  if (num_mixtures < 1) return "mixtures must be >= 1";
  if (dim < 1) return "dim must be >= 1";
  if (weights.rows() != num_states || weights.cols() != num_mixtures) {
    return fmt::format("weights is {}x{}, expected {}x{}", weights.rows(), weights.cols(),
                       num_states, num_mixtures);
  }
  if (static_cast<int>(means.size()) != num_states) {
    return fmt::format("means has {} states, expected {}", means.size(), num_states);
  }
  if (static_cast<int>(variances.size()) != num_states) {
    return fmt::format("variances has {} states, expected {}", variances.size(), num_states);
  }
  for (int j = 0; j < num_states; ++j) {
    if (std::string why = CheckStochasticRow(weights.row(j), fmt::format("weights[{}]", j));
        !why.empty()) {
      return why;
    }
    for (const auto& [m, name] : {std::pair{&means[static_cast<size_t>(j)], "means"},
                                  std::pair{&variances[static_cast<size_t>(j)], "variances"}}) {
      if (m->rows() != num_mixtures || m->cols() != dim) {
        return fmt::format("{}[{}] is {}x{}, expected {}x{}", name, j, m->rows(), m->cols(),
                           num_mixtures, dim);
      }
      if (!m->allFinite()) return fmt::format("{}[{}] holds a non-finite value", name, j);
    }
    if ((variances[static_cast<size_t>(j)].array() <= 0.0).any()) {
      return fmt::format("variances[{}] holds a value <= 0", j);
    }
  }
  return {};
}

Eigen::MatrixXd GaussianMixtureHmm::LogComponentDensities(
    int state, const Eigen::Ref<const Eigen::MatrixXd>& obs) const {
  const auto& mu = means[static_cast<size_t>(state)];
  const auto& var = variances[static_cast<size_t>(state)];
  const Eigen::Index t = obs.rows();
  Eigen::MatrixXd out(t, num_mixtures);
  const double log_2pi = std::log(2.0 * std::numbers::pi);
  for (int m = 0; m < num_mixtures; ++m) {
    const Eigen::RowVectorXd inv_var = var.row(m).cwiseInverse();
    const double log_norm =
        std::log(weights(state, m)) - 0.5 * (dim * log_2pi + var.row(m).array().log().sum());
    for (Eigen::Index k = 0; k < t; ++k) {
      const double maha = ((obs.row(k) - mu.row(m)).array().square() * inv_var.array()).sum();
      out(k, m) = log_norm - 0.5 * maha;
    }
  }
  return out;
}

Eigen::MatrixXd GaussianMixtureHmm::LogEmissions(
    const Eigen::Ref<const Eigen::MatrixXd>& obs) const {
  if (obs.cols() != dim) {
    Fail("observations have {} columns, the model has dim {}", obs.cols(), dim);
  }
  Eigen::MatrixXd out(obs.rows(), num_states);
  for (int j = 0; j < num_states; ++j) {
    const Eigen::MatrixXd comp = LogComponentDensities(j, obs);
    for (Eigen::Index k = 0; k < obs.rows(); ++k) {
      // log-sum-exp over the components.
      const double top = comp.row(k).maxCoeff();
      out(k, j) =
          std::isfinite(top) ? top + std::log((comp.row(k).array() - top).exp().sum()) : top;
    }
  }
  return out;
}

std::string DiscreteHmm::Validate() const {
  if (std::string why = CheckCommon(num_states, prior, transmat); !why.empty()) return why;
  if (num_symbols.empty()) return "a discrete model needs at least one stream";
  if (emissions.size() != num_symbols.size()) {
    return fmt::format("emissions has {} streams, expected {}", emissions.size(),
                       num_symbols.size());
  }
  for (size_t s = 0; s < num_symbols.size(); ++s) {
    if (num_symbols[s] < 1) return fmt::format("symbols[{}] must be >= 1", s);
    const auto& e = emissions[s];
    if (e.rows() != num_states || e.cols() != num_symbols[s]) {
      return fmt::format("emissions[{}] is {}x{}, expected {}x{}", s, e.rows(), e.cols(),
                         num_states, num_symbols[s]);
    }
    for (int j = 0; j < num_states; ++j) {
      if (std::string why = CheckStochasticRow(e.row(j), fmt::format("emissions[{}][{}]", s, j));
          !why.empty()) {
        return why;
      }
    }
  }
  return {};
}

Eigen::MatrixXd DiscreteHmm::LogEmissions(const Eigen::Ref<const Eigen::MatrixXi>& obs) const {
  if (obs.cols() != num_streams()) {
    Fail("observations have {} columns, the model has {} streams", obs.cols(), num_streams());
  }
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(obs.rows(), num_states);
  for (int s = 0; s < num_streams(); ++s) {
    const Eigen::MatrixXd log_e = emissions[static_cast<size_t>(s)].array().log();
    for (Eigen::Index k = 0; k < obs.rows(); ++k) {
      const int symbol = obs(k, s);
      if (symbol < 0 || symbol >= num_symbols[static_cast<size_t>(s)]) {
        Fail("observation {} of stream {} is symbol {}, outside 0..{}", k, s, symbol,
             num_symbols[static_cast<size_t>(s)] - 1);
      }
      out.row(k) += log_e.col(symbol).transpose();
    }
  }
  return out;
}

Eigen::MatrixXd InitialTransmat(Topology topology, int num_states, int max_jump,
                                double expected_duration) {
  const int q = num_states;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(q, q);
  for (int i = 0; i < q; ++i) {
    std::vector<int> next;
    if (topology == Topology::kLeftRight) {
      for (int j = i + 1; j <= std::min(q - 1, i + std::max(1, max_jump)); ++j) next.push_back(j);
    } else {
      for (int j = 0; j < q; ++j) {
        if (j != i) next.push_back(j);
      }
    }
    if (next.empty()) {
      a(i, i) = 1.0;
      continue;
    }
    double stay = expected_duration > 1.0 ? 1.0 - 1.0 / expected_duration
                                          : 1.0 / static_cast<double>(next.size() + 1);
    a(i, i) = stay;
    for (int j : next) a(i, j) = (1.0 - stay) / static_cast<double>(next.size());
  }
  return a;
}

Eigen::VectorXd InitialPrior(Topology topology, int num_states) {
  if (topology == Topology::kErgodic)
    return Eigen::VectorXd::Constant(num_states, 1.0 / num_states);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(num_states);
  p(0) = 1.0;
  return p;
}

}  // namespace pbdvr::hmm
