#pragma once
// HMM-based selection of the most consistent demonstrations in each cluster (thesis section
// 4.3.2, steps 3-8 of algorithm 4): STFT of each axis, one k-means codebook per axis over all
// demonstrations, one left-right HMM per cluster trained by Baum-Welch on the cluster's
// demonstrations, every demonstration scored by log P(O | lambda) (forward algorithm), and the
// n best of each cluster kept. A cluster with fewer than n demonstrations is not trained and
// keeps all of them (the thesis skips the selection there).
//
// Modes (what the HMM observes at each STFT frame):
//   thesis      the 3-vector of code-word indices (one per axis) as real numbers, Gaussian
//               mixture emissions (thesis eq. 4.5-4.6). The indices are those of the code
//               words ranked by the energy of their bins outside the Hamming window's main
//               lobe around DC (bins >= 2 * fft_length / window; selection.cc says why), so
//               nearby indices mean windows of similar shaking; the discrete mode keeps the
//               codebook's own symbols (the order does not matter to it).
//   discrete    the same symbols, one categorical emission per axis, product over the axes.
//   continuous  the magnitude spectra themselves (3 x bins values), Gaussian mixtures.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/core/enum_names.h"

#include "pbdvr/hmm/train.h"
#include "pbdvr/signal/stft.h"
#include "pbdvr/signal/vq.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::traj {

enum class SelectionMode { kThesis, kDiscrete, kContinuous };  // see above
inline constexpr EnumName<SelectionMode> kSelectionModeNames[] = {
    {SelectionMode::kThesis, "thesis"},
    {SelectionMode::kDiscrete, "discrete"},
    {SelectionMode::kContinuous, "continuous"}};
// The mode's option name ("thesis", ...); empty for a value outside the enum.
inline std::string_view ToString(SelectionMode m) { return NameOf(m, kSelectionModeNames); }

struct SelectionOptions {
  SelectionMode mode = SelectionMode::kThesis;
  int num_selected = 2;  // n, demonstrations kept per cluster (thesis: 2)
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct FeatureOptions {
  signal::StftOptions stft;
  signal::VqOptions vq;
  // One Baum-Welch start (the thesis's): the HMM is trained on every demonstration of the
  // cluster, the inconsistent one included, and better optima of that training likelihood fit
  // the inconsistent one too. Measured on ch4-exp5 (seed 1, 10 seeds of k-means/Baum-Welch):
  // the wiggly demonstration is rejected 7+ times with 1 start, 6 with 2, 2 with 8 (its demo 5
  // drew one wiggle then; with the >= 3 it draws since issue 14: 10, 9 and 8 of 10).
  // No split-and-merge moves either (they raise the training likelihood the same way).
  // A variance is re-estimated only from two frames' worth or more (hmm/train.h), a defect fix,
  // not a parameter of the thesis (which names Q, M and Baum-Welch, not the estimator's guard):
  // with ~95 frames over Q = 10 states x M = 2 components, a component often holds one frame,
  // and plain ML then shrinks it onto that frame down to the variance floor. The frame so
  // captured is the one unlike the others, usually a frame of the wiggly demonstration, which
  // then scores best of all (issue 14: ch4-exp5's route-study failures; seed 3 on route A: demo
  // 5's first frame from log density -7.2 to -3.6 in one iteration, enough to outrank demo 3).
  // Measured over 12 routes, thesis mode: seeds 1-25 273 -> 285 of 300, seeds 26-75 528 -> 549
  // of 600; continuous 287 -> 294, 592 -> 597; discrete (no variances) unchanged. Any threshold
  // in 1.1-3 frames gave the same 285 on seeds 1-25.
  hmm::HmmTrainOptions hmm = [] {
    hmm::HmmTrainOptions o;
    o.restarts = 1;
    o.split_merge = 0;
    o.min_variance_occupancy = 2.0;
    return o;
  }();
};

struct ClusterSelection {
  int cluster = 0;             // 1-based label
  std::vector<int> members;    // demo indices, best score first (index order when not trained)
  std::vector<double> loglik;  // log P(O | lambda) per member (same order); empty if not trained
  std::vector<bool> selected;  // per member (same order)
  bool trained = false;        // false: fewer than n members, selection skipped
  std::vector<double> convergence;  // total log-likelihood after 0, 1, ... re-estimations
  int iterations = 0;
  bool converged = false;
  std::string message;
};

struct SelectionResult {
  std::vector<ClusterSelection> clusters;  // in label order
  int frames_per_demo = 0;                 // STFT frames of each (equalized) demonstration
  bool codebook_capped = false;            // fewer distinct frames than L on some axis
  std::string summary;
};

// `demos`: equalized demonstrations, each N x 3 (metres); `labels`: 1-based cluster of each.
// Throws pbdvr::Error for invalid options, demos shorter than one STFT window, fewer STFT
// frames than HMM states, or labels that do not match the demos. `on_cluster(done, total)`, when
// given, is called on the calling thread as the clusters are done (for a progress line).
SelectionResult SelectConsistent(const SelectionOptions& options, const FeatureOptions& features,
                                 const std::vector<Eigen::MatrixXd>& demos,
                                 const std::vector<int>& labels,
                                 const std::function<void(size_t, size_t)>& on_cluster = {});

}  // namespace pbdvr::traj
