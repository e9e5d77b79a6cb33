#pragma once
// Baum-Welch training over several sequences (thesis appendix B.3-B.4; Rabiner's
// multiple-observation re-estimation, eq. 109-110: the expected counts of every sequence are
// summed before normalising, each sequence's posteriors already being divided by its own
// P(O_k | lambda)).
//
// Initialisation (several starts, init.h): start 0 segments each sequence evenly over the Q
// states (frame t of a T-frame sequence goes to state floor(t Q / T)); start 1 cuts each
// sequence into the Q runs of the best piecewise-constant fit (change points; each dimension
// weighted by its noise variance E[(o_t+1 - o_t)^2] / 2), so that a sequence's long rest at its
// end does not take most of the states as it does under the even split; starts 2 ..
// restarts-1 cut each sequence into Q runs of random lengths; each start is refined by segmental
// k-means (k-means mixtures per state, duration-informed transitions from the segment counts,
// Viterbi re-segmentation until it settles) and then trained by Baum-Welch. The run with the
// highest final training likelihood is kept (ties: the lowest start). Then up to split_merge
// split-and-merge moves (init.h: two states merged, a third cut in two in time) are tried on the
// kept run's Viterbi segmentation, each run for a few Baum-Welch iterations; a move whose run
// trains better replaces the kept run (and is run on to convergence), so the kept likelihood
// only rises. Never kept: a run below the training likelihood of the segmental k-means start of
// start 0 (that start itself is returned then). Starts and moves run in parallel
// (pbdvr::ParallelFor); each has its own seed, so the result does not depend on the thread
// count. Discrete models start from the per-state symbol counts of the even split.
//
// Why split and merge (issue 14, sequences of a left-right model that end in a long rest):
// Baum-Welch from any segmentation tends to stop where several states share the rest at the end
// and one state spans several moving ones; more random starts hardly help (12 starts: held-out
// gap mean 1.49%, worst 2.07%), a move does (2 starts + 6 moves: mean 1.30%, worst 1.85%; Baum-
// Welch from the generating model itself: mean 1.00%).
//
// Variance floor: every re-estimated variance of dimension d is at least
//   max(variance_floor, relative_variance_floor * pooled variance of dimension d),
// the pooled variance taken over all training frames. Clamping to the floor is the exact
// maximiser of the constrained M-step, so the likelihood still never decreases.
// Components whose occupancy is (numerically) zero keep their previous mean and variance.
// A component whose occupancy is below min_variance_occupancy (expected frames) moves its mean
// but keeps its variance: a spread estimated from about one frame is the distance of that frame
// to itself, so maximum likelihood shrinks such a component onto its frame, down to the floor
// (the singularity of Gaussian mixtures), and that frame then scores higher than any frame the
// states share; the mixture initialisation (init.h) already gives a one-frame k-means group the
// state's variance for this reason. The update is then a generalised EM step (the variance is
// held, the rest maximised), so the likelihood still never decreases. 0: plain ML.
// Discrete emissions are floored at probability_floor and renormalised (0 = plain ML, the
// setting under which the likelihood provably never decreases).
//
// Convergence (as Murphy's HMM toolbox, used by the thesis): stop when
//   |L_k - L_{k-1}| / ((|L_k| + |L_{k-1}| + eps) / 2) < tolerance,
// or after max_iterations re-estimations.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/core/options.h"
#include "pbdvr/hmm/model.h"

namespace pbdvr::hmm {

struct HmmTrainOptions {
  int num_states = 10;                       // Q, hidden states (thesis: 10)
  int num_mixtures = 2;                      // M, Gaussian components per state (thesis: 2)
  Topology topology = Topology::kLeftRight;  // leftright (Bakis) | ergodic
  int max_jump = 1;                          // left-right: largest forward jump i -> i + max_jump
  int max_iterations = 50;                   // cap on Baum-Welch re-estimations
  double tolerance = 1e-4;                   // relative change of the total log-likelihood
  double variance_floor = 1e-6;              // absolute floor on every variance (units^2)
  double relative_variance_floor = 1e-3;     // floor as a fraction of the pooled variance
  double min_variance_occupancy = 0.0;       // re-estimate a variance from >= this many frames
                                             // (expected count; 0 = always, see above)
  double probability_floor = 1e-5;           // discrete models: floor on emission probabilities
  int kmeans_attempts = 3;                   // k-means restarts of the mixture initialisation
  int restarts = 2;          // Gaussian mixtures: Baum-Welch runs from different starts
  int split_merge = 6;       // Gaussian mixtures: split-and-merge moves tried on the best run
  uint64_t random_seed = 1;  // segmentations and k-means of the starts

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

enum class TrainStatus { kConverged, kMaxIterations };
// The status as a name in lower snake case (e.g. "max_iterations"); empty for a value outside the
// enum.
std::string_view ToString(TrainStatus status);

// loglik_history[k] = sum over sequences of log P(O | lambda_k), lambda_0 the initial model
// and lambda_k the model after k re-estimations (figure 4.12 of the thesis); it has
// iterations + 1 entries and the returned model is lambda_iterations.
template <typename Model>
struct TrainResult {
  Model model;
  std::vector<double> loglik_history;
  int iterations = 0;
  TrainStatus status = TrainStatus::kMaxIterations;
  std::string message;
  std::string summary;
  // Restarts (Gaussian mixtures; a discrete model has one start, 0).
  int start = 0;              // the start whose run was kept (0 .. restarts - 1)
  double start_loglik = 0.0;  // training log-likelihood of the segmental k-means start 0
  std::vector<double> final_loglik_per_start;  // after Baum-Welch, per start (train only)
  int moves = 0;                               // split-and-merge moves kept (train only)
};
using GmmTrainResult = TrainResult<GaussianMixtureHmm>;
using DiscreteTrainResult = TrainResult<DiscreteHmm>;

// Throws pbdvr::Error (naming the 0-based sequence) when there is no sequence, a sequence has
// fewer frames than states, column counts differ, or a value is not finite.
GmmTrainResult TrainGmmHmm(const HmmTrainOptions& options,
                           const std::vector<Eigen::MatrixXd>& sequences);
// Baum-Welch from a given model (no initialisation): for tests and for refining a model.
GmmTrainResult RefineGmmHmm(const HmmTrainOptions& options, GaussianMixtureHmm model,
                            const std::vector<Eigen::MatrixXd>& sequences);

// num_symbols: alphabet size per stream; empty = 1 + the largest symbol seen in each stream.
// Symbols must be >= 0 (and < num_symbols when given).
DiscreteTrainResult TrainDiscreteHmm(const HmmTrainOptions& options,
                                     const std::vector<Eigen::MatrixXi>& sequences,
                                     std::vector<int> num_symbols = {});
DiscreteTrainResult RefineDiscreteHmm(const HmmTrainOptions& options, DiscreteHmm model,
                                      const std::vector<Eigen::MatrixXi>& sequences);

}  // namespace pbdvr::hmm
