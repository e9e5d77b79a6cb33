#pragma once
// HMM parameters lambda = (A, B, pi) (thesis appendix B, Rabiner 1989).
//   GaussianMixtureHmm: b_j(o) = sum_m c_jm N(o; mu_jm, diag(U_jm)) (thesis eq. 4.5-4.6,
//     diagonal covariances as in the thesis's experiments).
//   DiscreteHmm: S independent streams, stream s a categorical over L_s symbols per state;
//     b_j(o) = prod_s B_s(j, o_s) (one categorical per axis, product over axes).
// Observations are one row per time step: Eigen::MatrixXd T x dim for Gaussian mixtures,
// Eigen::MatrixXi T x streams (symbols 0..L_s-1) for discrete models.

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/core/enum_names.h"

namespace pbdvr::hmm {

enum class Topology {
  kLeftRight,  // Bakis: start in state 0, a_ij = 0 unless i <= j <= i + max_jump
  kErgodic,    // every transition allowed
};
inline constexpr EnumName<Topology> kTopologyNames[] = {{Topology::kLeftRight, "leftright"},
                                                        {Topology::kErgodic, "ergodic"}};
// The option name ("leftright", "ergodic"); empty for a value outside the enum.
inline std::string_view ToString(Topology t) { return NameOf(t, kTopologyNames); }

struct GaussianMixtureHmm {
  int num_states = 0;                      // Q
  int num_mixtures = 0;                    // M
  int dim = 0;                             // D
  Eigen::VectorXd prior;                   // Q
  Eigen::MatrixXd transmat;                // Q x Q, row i = P(next | i)
  Eigen::MatrixXd weights;                 // Q x M, rows sum to 1
  std::vector<Eigen::MatrixXd> means;      // Q entries, each M x D
  std::vector<Eigen::MatrixXd> variances;  // Q entries, each M x D, all > 0

  // Empty when shapes agree, numbers are finite, prior/transmat/weights rows are stochastic
  // (within 1e-6, entries >= 0) and variances are positive; else a one-line reason.
  std::string Validate() const;
  // log b_j(o_t) for every t and j: T x Q (computed in log space; never underflows).
  Eigen::MatrixXd LogEmissions(const Eigen::Ref<const Eigen::MatrixXd>& obs) const;
  // log(c_jm N(o; mu_jm, U_jm)) for one state: T x M.
  Eigen::MatrixXd LogComponentDensities(int state,
                                        const Eigen::Ref<const Eigen::MatrixXd>& obs) const;
};

struct DiscreteHmm {
  int num_states = 0;                      // Q
  std::vector<int> num_symbols;            // L_s per stream
  Eigen::VectorXd prior;                   // Q
  Eigen::MatrixXd transmat;                // Q x Q
  std::vector<Eigen::MatrixXd> emissions;  // per stream: Q x L_s, rows sum to 1

  int num_streams() const { return static_cast<int>(num_symbols.size()); }
  std::string Validate() const;
  // T x Q; -inf where a symbol has probability 0. Throws pbdvr::Error when a symbol is out of
  // range or obs has the wrong number of columns.
  Eigen::MatrixXd LogEmissions(const Eigen::Ref<const Eigen::MatrixXi>& obs) const;
};

// The transition matrix a topology allows, initialised from an expected state duration of
// `expected_duration` steps: a_ii = 1 - 1/d, the rest spread evenly over the allowed
// successors (left-right: j = i+1 .. i+max_jump, clipped at the last state, whose a_QQ = 1;
// ergodic: all j != i). d <= 1 spreads everything evenly.
Eigen::MatrixXd InitialTransmat(Topology topology, int num_states, int max_jump,
                                double expected_duration);
// Left-right: (1, 0, ..., 0); ergodic: uniform.
Eigen::VectorXd InitialPrior(Topology topology, int num_states);

}  // namespace pbdvr::hmm
