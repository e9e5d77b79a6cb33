#pragma once
// Starts for Baum-Welch on Gaussian-mixture HMMs (used by TrainGmmHmm, see train.h).
//
// A start is a segmentation of every training sequence into states, refined by segmental
// k-means (Juang & Rabiner 1990): fit the model to the segments (k-means mixtures per state,
// transitions from the segment counts), re-segment every sequence by Viterbi, repeat until the
// segmentation no longer changes. Of the models met on the way the one with the highest
// training likelihood is the start.
//
// Transitions from a segmentation (duration-informed): a_ij is proportional to the number of
// frames t with state i at t and j at t + 1, plus one pseudo-transition spread as
// InitialTransmat (so no allowed transition starts at 0 and states the segmentation never left
// stay reachable). A state segmented over F frames in n visits thus starts with
// a_ii ~ 1 - n / F, one over its observed mean duration, instead of the mean sequence length
// over Q that an even split implies for every state.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/core/random.h"
#include "pbdvr/hmm/model.h"
#include "pbdvr/hmm/train.h"

namespace pbdvr::hmm::internal {

// Per sequence, the state of each frame.
using Segmentation = std::vector<std::vector<int>>;

// Frame t of a T-frame sequence in state floor(t Q / T).
Segmentation EvenSegmentation(const std::vector<Eigen::MatrixXd>& sequences, int num_states);
// Every sequence cut into Q consecutive runs (each >= 1 frame; needs T >= Q) with random
// relative lengths shared by all sequences, scaled to a span between the sequence's own length
// (as the even split) and the shortest sequence's length with the remainder in the last state
// (as when sequences end at rest), the mix drawn once per call.
Segmentation RandomSegmentation(const std::vector<Eigen::MatrixXd>& sequences, int num_states,
                                Rng& rng);

// Every sequence cut on its own into Q consecutive runs (each >= 1 frame) that minimise the
// sum over runs of the squared deviations from the run's mean, each dimension divided by
// `scale` (its pooled variance): the optimal piecewise-constant fit (Bellman's dynamic
// programme, O(Q T^2) per sequence; beyond 2000 frames runs start at multiples of a block of
// frames). Where a sequence moves fast it gets short runs and where it rests (typically its
// end) one long run, so states follow the data rather than the clock.
Segmentation ChangePointSegmentation(const std::vector<Eigen::MatrixXd>& sequences, int num_states,
                                     const Eigen::RowVectorXd& scale);

// Transition matrix and prior from a segmentation (see above).
Eigen::MatrixXd SegmentTransmat(Topology topology, int num_states, int max_jump,
                                const Segmentation& segmentation);
Eigen::VectorXd SegmentPrior(Topology topology, int num_states, const Segmentation& segmentation);

// A split-and-merge move on a segmentation (Ueda et al. 2000's SMEM, applied to HMM states):
// two states merge into one and a third is cut in two, so the number of states stays Q. Costs
// are sums of squared deviations from the state means, each dimension divided by `scale`: a
// merge costs the rise of that sum, a split of state s gains its fall when every run of s is cut
// at its best point in time (the frames from there on go to the new state, placed right after
// s). Left-right: only neighbours merge. Moves are ranked by gain minus cost; `rank` picks one
// (0 = the best). nullopt: no such move (fewer than 3 states or `rank` too large).
std::optional<Segmentation> SplitMerge(const std::vector<Eigen::MatrixXd>& sequences,
                                       const Segmentation& segmentation, int num_states,
                                       Topology topology, const Eigen::RowVectorXd& scale,
                                       int rank);

struct Start {
  GaussianMixtureHmm model;
  double loglik = 0.0;  // total training log-likelihood of `model`
};

// Segmental k-means from `segmentation`; k-means of state j seeded from Rng::Derive(seed, j).
// `floor` is the per-dimension variance floor of train.h.
Start SegmentalKMeans(const HmmTrainOptions& options, const std::vector<Eigen::MatrixXd>& sequences,
                      Segmentation segmentation, const Eigen::RowVectorXd& floor, uint64_t seed,
                      int max_rounds = 10);

}  // namespace pbdvr::hmm::internal
