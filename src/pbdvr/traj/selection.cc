#include "pbdvr/traj/selection.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <thread>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/hmm/inference.h"
#include "pbdvr/signal/spectral_symbols.h"
#include "pbdvr/traj/cluster.h"

namespace pbdvr::traj {
namespace {

// The thesis mode's Gaussians measure distances between code-word indices, so the index order
// must mean something about the spectra (the thesis leaves it to MATLAB's k-means labels, i.e.
// an arbitrary order; a random order here: 80.0% on seeds 1-25 and 79.8% on 26-75 of the route
// study below). The spectra hold mostly the window's mean position (the DC bin and its leakage),
// and k-means spends the 64 code words on it: the index of the codebook's canonical order
// (increasing norm) tracks where the hand is, and so did an order by the energy of bins 1..15,
// as bins 1-2 lie inside the main lobe of the Hamming window around DC. Where the hand is, the
// smooth demos' own via-point jitter (12 mm per axis) moves as much as the wiggles do (issue 14:
// on seed 46, failing on 9 of 12 routes, demo 5 deviates from the mean of the other four by
// 11-13 mm RMS, smooth demos 2-4 by 13-17 mm; its high-passed motion is twice theirs). The
// code words are therefore numbered by the energy of their bins outside that lobe (ties: the
// canonical order): how much the axis shakes within the window. The lobe's half-width is 2 bins
// of a window-length DFT (4 pi / N), 2 * fft_length / window bins of the zero-padded one,
// rounded up: for the thesis's 20-point window padded to 30, bins 1-2 carry 72% and 23% of the
// DC's amplitude, bins >= 3 at most 1.7% (bin 3 is on the lobe's skirt, its null at 3.16 bins),
// while a 3 Hz wiggle (~60 samples/s) keeps 23% of its amplitude in bin 3. Route study (issue
// 14 part 3, 12 routes, thesis mode): bins >= 1 (the order before) 285/300 on seeds 1-25,
// 549/600 on 26-75, 523/600 on 76-125; bins >= 3 295, 587, 587 (76-125 looked at only after the
// choice); bins >= 2 296, 578; bins >= 4 283, 555 (beyond bin 3 the FASTRAK noise outweighs the
// wiggle); ch4-exp5 itself (seed 1, 1000 seeds of k-means/Baum-Welch, the thesis's 94%): 89.9% ->
// 97.5%. The codebook and the symbols are unchanged: the discrete and continuous modes do not
// see this order. Removing each frame's mean before the DFT instead (the codebook then trained
// on offset-free spectra) lowered the rate from 87.0% to 77.0% here and from 92.3% to 50.3% in
// the continuous mode (plain Poisson wiggles, seeds 1-25): the position has to stay in the code
// words, only their numbering should not be the position.
int FirstBinOutsideMainLobe(const signal::StftOptions& stft, int bins) {
  const int k = (2 * stft.fft_length + stft.window_samples - 1) / stft.window_samples;
  return std::clamp(k, 1, std::max(1, bins - 1));
}

std::vector<int> OffLobeEnergyRank(const signal::Codebook& codebook, int first_bin) {
  const int l = codebook.size();
  const Eigen::MatrixXd& w = codebook.codewords;
  Eigen::VectorXd energy = Eigen::VectorXd::Zero(l);
  if (w.cols() > first_bin) energy = w.rightCols(w.cols() - first_bin).rowwise().squaredNorm();
  std::vector<int> order(static_cast<size_t>(l));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return energy(a) < energy(b); });
  std::vector<int> rank(static_cast<size_t>(l));
  for (int r = 0; r < l; ++r) rank[static_cast<size_t>(order[static_cast<size_t>(r)])] = r;
  return rank;
}

// Symbols of every demo as real-valued observations, relabelled by OffLobeEnergyRank per axis.
std::vector<Eigen::MatrixXd> ThesisObservations(const signal::StftOptions& stft,
                                                const signal::SpectralSymbolsResult& symbols) {
  std::vector<std::vector<int>> rank;
  for (const auto& c : symbols.codebooks) {
    rank.push_back(OffLobeEnergyRank(c, FirstBinOutsideMainLobe(stft, c.codewords.cols())));
  }
  std::vector<Eigen::MatrixXd> out;
  for (const auto& s : symbols.symbols) {
    Eigen::MatrixXd o(s.rows(), s.cols());
    for (Eigen::Index t = 0; t < s.rows(); ++t) {
      for (Eigen::Index a = 0; a < s.cols(); ++a) {
        o(t, a) = rank[static_cast<size_t>(a)][static_cast<size_t>(s(t, a))];
      }
    }
    out.push_back(std::move(o));
  }
  return out;
}

// Trains one cluster's HMM, scores its members and selects the n best (sel.cluster is set).
void ScoreCluster(const SelectionOptions& options, const FeatureOptions& features,
                  const signal::SpectralSymbolsResult& symbols,
                  const std::vector<Eigen::MatrixXd>& thesis_obs, const std::vector<int>& alphabet,
                  const std::vector<int>& idx, ClusterSelection& sel) {
  std::vector<double> scores(idx.size());
  if (options.mode == SelectionMode::kDiscrete) {
    std::vector<Eigen::MatrixXi> seqs;
    for (int i : idx) seqs.push_back(symbols.symbols[i]);
    const hmm::DiscreteTrainResult fit = hmm::TrainDiscreteHmm(features.hmm, seqs, alphabet);
    for (size_t k = 0; k < idx.size(); ++k) scores[k] = hmm::LogLikelihood(fit.model, seqs[k]);
    sel.convergence = fit.loglik_history;
    sel.iterations = fit.iterations;
    sel.converged = fit.status == hmm::TrainStatus::kConverged;
    sel.message = fit.summary;
  } else {
    std::vector<Eigen::MatrixXd> seqs;
    for (int i : idx)
      seqs.push_back(options.mode == SelectionMode::kThesis ? thesis_obs[i] : symbols.spectra[i]);
    const hmm::GmmTrainResult fit = hmm::TrainGmmHmm(features.hmm, seqs);
    for (size_t k = 0; k < idx.size(); ++k) scores[k] = hmm::LogLikelihood(fit.model, seqs[k]);
    sel.convergence = fit.loglik_history;
    sel.iterations = fit.iterations;
    sel.converged = fit.status == hmm::TrainStatus::kConverged;
    sel.message = fit.summary;
  }
  for (size_t k = 0; k < idx.size(); ++k) {
    if (std::isnan(scores[k])) {
      Fail("cluster {}: the log-likelihood of demonstration {} is not a number", sel.cluster,
           idx[k]);
    }
  }
  // Best first; equal scores keep input order so the choice is reproducible.
  std::vector<size_t> order(idx.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return scores[a] > scores[b]; });
  for (size_t r = 0; r < order.size(); ++r) {
    sel.members.push_back(idx[order[r]]);
    sel.loglik.push_back(scores[order[r]]);
    sel.selected.push_back(static_cast<int>(r) < options.num_selected);
  }
  sel.trained = true;
}

}  // namespace

std::string SelectionOptions::Check() const {
  if (ToString(mode).empty()) {
    return "selection mode must be thesis, discrete or continuous";
  }
  if (num_selected < 1) return "number of selected demonstrations per cluster must be >= 1";
  return {};
}

void SelectionOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.AddEnum(section, "mode", &mode, kSelectionModeNames,
                   "HMM observations: code-word indices with Gaussians (thesis), symbols with "
                   "categorical emissions (discrete), or the spectra (continuous)");
  registry.Add(section, "num_selected", &num_selected,
               "n, the most consistent demonstrations kept per cluster");
}

SelectionResult SelectConsistent(const SelectionOptions& options, const FeatureOptions& features,
                                 const std::vector<Eigen::MatrixXd>& demos,
                                 const std::vector<int>& labels,
                                 const std::function<void(size_t, size_t)>& on_cluster) {
  for (const std::string& problem :
       {options.Check(), features.stft.Check(), features.vq.Check(), features.hmm.Check()}) {
    if (!problem.empty()) Fail("{}", problem);
  }
  if (demos.empty()) Fail("no demonstrations to select from");
  if (labels.size() != demos.size()) {
    Fail("{} cluster labels for {} demonstrations", labels.size(), demos.size());
  }
  for (int l : labels) {
    if (l < 1) Fail("cluster labels must be >= 1");
  }
  SelectionResult result;
  // Every sequence must offer at least one frame per state of a left-right model.
  int min_frames = features.stft.NumFrames(static_cast<int>(demos[0].rows()));
  for (const auto& d : demos) {
    min_frames = std::min(min_frames, features.stft.NumFrames(static_cast<int>(d.rows())));
  }
  result.frames_per_demo = min_frames;
  const auto members = ClusterMembers(labels);
  const bool any_trained = std::any_of(members.begin(), members.end(), [&](const auto& m) {
    return static_cast<int>(m.size()) >= options.num_selected;
  });
  if (any_trained && min_frames < features.hmm.num_states) {
    Fail(
        "demonstrations of {} samples give {} STFT frames (window {}, hop {}), fewer than the "
        "{} HMM states: use fewer states (--hmm.states) or a shorter hop",
        demos[0].rows(), min_frames, features.stft.window_samples, features.stft.hop_samples,
        features.hmm.num_states);
  }
  const signal::SpectralSymbolsResult symbols =
      signal::SpectralSymbols(features.stft, features.vq, demos);
  result.codebook_capped = symbols.capped;
  std::vector<int> alphabet;
  for (const auto& c : symbols.codebooks) alphabet.push_back(c.size());
  const std::vector<Eigen::MatrixXd> thesis_obs = options.mode == SelectionMode::kThesis
                                                      ? ThesisObservations(features.stft, symbols)
                                                      : std::vector<Eigen::MatrixXd>{};

  // One HMM per cluster, the clusters spread over the cores (each one's restarts take the
  // threads left idle); every cluster fills its own slot, so the result does not depend on
  // the thread count, and the first failing cluster's error is the one reported.
  result.clusters.resize(members.size());
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<size_t> done{0};
  if (on_cluster) on_cluster(0, members.size());
  // Discrete training draws its own progress line, which only the calling thread may do.
  const int threads = options.mode == SelectionMode::kDiscrete ? 1 : 0;
  ParallelFor(
      members.size(),
      [&](size_t c) {
        ClusterSelection& sel = result.clusters[c];
        sel.cluster = static_cast<int>(c) + 1;
        const std::vector<int>& idx = members[c];
        if (static_cast<int>(idx.size()) < options.num_selected) {
          sel.members = idx;
          sel.selected.assign(idx.size(), true);
          sel.message = fmt::format("{} demonstration(s), fewer than n = {}: selection skipped",
                                    idx.size(), options.num_selected);
        } else {
          ScoreCluster(options, features, symbols, thesis_obs, alphabet, idx, sel);
        }
        const size_t finished = ++done;
        if (on_cluster && std::this_thread::get_id() == caller && finished < members.size()) {
          on_cluster(finished, members.size());
        }
      },
      threads);
  int trained = 0, skipped = 0;
  for (const auto& sel : result.clusters) ++(sel.trained ? trained : skipped);
  if (on_cluster) on_cluster(members.size(), members.size());
  result.summary = fmt::format(
      "{} mode: {} frames per demo, codebooks of {} code words; {} cluster(s) trained, {} "
      "skipped (fewer than n = {})",
      ToString(options.mode), min_frames, alphabet.empty() ? 0 : alphabet[0], trained, skipped,
      options.num_selected);
  return result;
}

}  // namespace pbdvr::traj
