#include "pbdvr/hmm/inference.h"

#include <cmath>
#include <limits>

#include "pbdvr/core/error.h"

namespace pbdvr::hmm {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

void CheckShapes(const Eigen::Ref<const Eigen::VectorXd>& prior,
                 const Eigen::Ref<const Eigen::MatrixXd>& transmat,
                 const Eigen::Ref<const Eigen::MatrixXd>& log_emissions) {
  const Eigen::Index q = prior.size();
  if (q == 0 || transmat.rows() != q || transmat.cols() != q || log_emissions.cols() != q) {
    Fail("HMM inference: inconsistent shapes (prior {}, transmat {}x{}, emissions {} states)", q,
         transmat.rows(), transmat.cols(), log_emissions.cols());
  }
  if (log_emissions.rows() == 0) Fail("HMM inference: empty observation sequence");
}

// Emissions of step t scaled by their largest value: b'_t = exp(log b_t - m_t). Returns m_t
// (-inf when no state can emit o_t).
double ScaledEmissions(const Eigen::Ref<const Eigen::MatrixXd>& log_emissions, Eigen::Index t,
                       Eigen::VectorXd* out) {
  const double top = log_emissions.row(t).maxCoeff();
  if (!(top > kNegInf)) return kNegInf;
  *out = (log_emissions.row(t).array() - top).exp().transpose();
  return top;
}

// The scaled forward pass: alpha (T x Q, rows sum to 1), scales c_t and max-shifts m_t.
// Returns false when P(O | lambda) = 0.
bool Forward(const Eigen::Ref<const Eigen::VectorXd>& prior,
             const Eigen::Ref<const Eigen::MatrixXd>& transmat,
             const Eigen::Ref<const Eigen::MatrixXd>& log_emissions, Eigen::MatrixXd* alpha,
             Eigen::VectorXd* scale, Eigen::VectorXd* shift, double* loglik) {
  const Eigen::Index t_len = log_emissions.rows(), q = prior.size();
  alpha->resize(t_len, q);
  scale->resize(t_len);
  shift->resize(t_len);
  Eigen::VectorXd b(q), a(q);
  double total = 0.0;
  for (Eigen::Index t = 0; t < t_len; ++t) {
    const double m = ScaledEmissions(log_emissions, t, &b);
    if (!(m > kNegInf)) {
      *loglik = kNegInf;
      return false;
    }
    if (t == 0) {
      a = prior.cwiseProduct(b);
    } else {
      a = (transmat.transpose() * alpha->row(t - 1).transpose()).cwiseProduct(b);
    }
    const double c = a.sum();
    if (!(c > 0.0)) {
      *loglik = kNegInf;
      return false;
    }
    alpha->row(t) = (a / c).transpose();
    (*scale)(t) = c;
    (*shift)(t) = m;
    total += std::log(c) + m;
  }
  *loglik = total;
  return true;
}

}  // namespace

double ForwardLogLikelihood(const Eigen::Ref<const Eigen::VectorXd>& prior,
                            const Eigen::Ref<const Eigen::MatrixXd>& transmat,
                            const Eigen::Ref<const Eigen::MatrixXd>& log_emissions) {
  CheckShapes(prior, transmat, log_emissions);
  Eigen::MatrixXd alpha;
  Eigen::VectorXd scale, shift;
  double loglik = 0.0;
  Forward(prior, transmat, log_emissions, &alpha, &scale, &shift, &loglik);
  return loglik;
}

double BackwardLogLikelihood(const Eigen::Ref<const Eigen::VectorXd>& prior,
                             const Eigen::Ref<const Eigen::MatrixXd>& transmat,
                             const Eigen::Ref<const Eigen::MatrixXd>& log_emissions) {
  CheckShapes(prior, transmat, log_emissions);
  const Eigen::Index t_len = log_emissions.rows(), q = prior.size();
  // Its own scaling (each beta_t renormalised to sum 1), independent of the forward pass.
  Eigen::VectorXd beta = Eigen::VectorXd::Ones(q), b(q);
  double log_scale = 0.0;
  for (Eigen::Index t = t_len - 2; t >= 0; --t) {
    const double m = ScaledEmissions(log_emissions, t + 1, &b);
    if (!(m > kNegInf)) return kNegInf;
    const Eigen::VectorXd v = transmat * b.cwiseProduct(beta);
    const double s = v.sum();
    if (!(s > 0.0)) return kNegInf;
    beta = v / s;
    log_scale += std::log(s) + m;
  }
  const double m0 = ScaledEmissions(log_emissions, 0, &b);
  if (!(m0 > kNegInf)) return kNegInf;
  const double p = prior.cwiseProduct(b).cwiseProduct(beta).sum();
  if (!(p > 0.0)) return kNegInf;
  return std::log(p) + m0 + log_scale;
}

ForwardBackwardResult ForwardBackward(const Eigen::Ref<const Eigen::VectorXd>& prior,
                                      const Eigen::Ref<const Eigen::MatrixXd>& transmat,
                                      const Eigen::Ref<const Eigen::MatrixXd>& log_emissions) {
  CheckShapes(prior, transmat, log_emissions);
  const Eigen::Index t_len = log_emissions.rows(), q = prior.size();
  ForwardBackwardResult result;
  result.gamma = Eigen::MatrixXd::Zero(t_len, q);
  result.xi_sum = Eigen::MatrixXd::Zero(q, q);
  Eigen::MatrixXd alpha;
  Eigen::VectorXd scale, shift;
  if (!Forward(prior, transmat, log_emissions, &alpha, &scale, &shift, &result.loglik)) {
    return result;
  }
  // Backward with the forward scales, so that gamma_t = alpha_t .* beta_t directly.
  Eigen::VectorXd beta = Eigen::VectorXd::Ones(q), b(q);
  result.gamma.row(t_len - 1) = alpha.row(t_len - 1);
  for (Eigen::Index t = t_len - 2; t >= 0; --t) {
    b = (log_emissions.row(t + 1).array() - shift(t + 1)).exp().transpose();
    const Eigen::VectorXd bb = b.cwiseProduct(beta) / scale(t + 1);
    result.xi_sum += transmat.cwiseProduct(alpha.row(t).transpose() * bb.transpose());
    beta = transmat * bb;
    Eigen::RowVectorXd g = alpha.row(t).cwiseProduct(beta.transpose());
    const double s = g.sum();
    result.gamma.row(t) = s > 0.0 ? Eigen::RowVectorXd(g / s) : g;
  }
  return result;
}

ViterbiResult Viterbi(const Eigen::Ref<const Eigen::VectorXd>& prior,
                      const Eigen::Ref<const Eigen::MatrixXd>& transmat,
                      const Eigen::Ref<const Eigen::MatrixXd>& log_emissions) {
  CheckShapes(prior, transmat, log_emissions);
  const Eigen::Index t_len = log_emissions.rows(), q = prior.size();
  const Eigen::MatrixXd log_a = transmat.array().log();
  Eigen::VectorXd delta = prior.array().log().matrix() + log_emissions.row(0).transpose();
  Eigen::MatrixXi back(t_len, q);
  Eigen::VectorXd next(q);
  for (Eigen::Index t = 1; t < t_len; ++t) {
    for (Eigen::Index j = 0; j < q; ++j) {
      Eigen::Index best = 0;
      double best_v = delta(0) + log_a(0, j);
      for (Eigen::Index i = 1; i < q; ++i) {
        const double v = delta(i) + log_a(i, j);
        if (v > best_v) {
          best_v = v;
          best = i;
        }
      }
      back(t, j) = static_cast<int>(best);
      next(j) = best_v + log_emissions(t, j);
    }
    delta = next;
  }
  ViterbiResult result;
  Eigen::Index last = 0;
  result.log_prob = delta.maxCoeff(&last);
  result.states.resize(static_cast<size_t>(t_len));
  result.states.back() = static_cast<int>(last);
  for (Eigen::Index t = t_len - 1; t > 0; --t) {
    result.states[static_cast<size_t>(t - 1)] = back(t, result.states[static_cast<size_t>(t)]);
  }
  if (std::isnan(result.log_prob)) result.log_prob = kNegInf;
  return result;
}

double LogLikelihood(const GaussianMixtureHmm& model,
                     const Eigen::Ref<const Eigen::MatrixXd>& obs) {
  if (obs.rows() == 0) Fail("HMM: empty observation sequence");
  return ForwardLogLikelihood(model.prior, model.transmat, model.LogEmissions(obs));
}

double LogLikelihood(const DiscreteHmm& model, const Eigen::Ref<const Eigen::MatrixXi>& obs) {
  if (obs.rows() == 0) Fail("HMM: empty observation sequence");
  return ForwardLogLikelihood(model.prior, model.transmat, model.LogEmissions(obs));
}

ViterbiResult Viterbi(const GaussianMixtureHmm& model,
                      const Eigen::Ref<const Eigen::MatrixXd>& obs) {
  if (obs.rows() == 0) Fail("HMM: empty observation sequence");
  return Viterbi(model.prior, model.transmat, model.LogEmissions(obs));
}

ViterbiResult Viterbi(const DiscreteHmm& model, const Eigen::Ref<const Eigen::MatrixXi>& obs) {
  if (obs.rows() == 0) Fail("HMM: empty observation sequence");
  return Viterbi(model.prior, model.transmat, model.LogEmissions(obs));
}

}  // namespace pbdvr::hmm
