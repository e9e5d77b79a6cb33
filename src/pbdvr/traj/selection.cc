#include "pbdvr/traj/selection.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/hmm/inference.h"
#include "pbdvr/signal/spectral_symbols.h"
#include "pbdvr/traj/cluster.h"

namespace pbdvr::traj {

std::string SelectionOptions::Check() const {
  if (mode != "thesis" && mode != "discrete" && mode != "continuous") {
    return "selection mode must be thesis, discrete or continuous";
  }
  if (num_selected < 1) return "number of selected demonstrations per cluster must be >= 1";
  return {};
}

void SelectionOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.AddChoice(section, "mode", &mode, {"thesis", "discrete", "continuous"},
                     "HMM observations: code-word indices with Gaussians (thesis), symbols with "
                     "categorical emissions (discrete), or the spectra (continuous)");
  registry.Add(section, "num_selected", &num_selected,
               "n, the most consistent demonstrations kept per cluster");
}

SelectionResult SelectConsistent(const SelectionOptions& options, const FeatureOptions& features,
                                 const std::vector<Eigen::MatrixXd>& demos,
                                 const std::vector<int>& labels) {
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
        "{} HMM states: use fewer states (--hmm.num_states) or a shorter hop",
        demos[0].rows(), min_frames, features.stft.window_samples, features.stft.hop_samples,
        features.hmm.num_states);
  }
  const signal::SpectralSymbolsResult symbols =
      signal::SpectralSymbols(features.stft, features.vq, demos);
  result.codebook_capped = symbols.capped;
  std::vector<int> alphabet;
  for (const auto& c : symbols.codebooks) alphabet.push_back(c.size());

  int trained = 0, skipped = 0;
  for (size_t c = 0; c < members.size(); ++c) {
    ClusterSelection sel;
    sel.cluster = static_cast<int>(c) + 1;
    const std::vector<int>& idx = members[c];
    if (static_cast<int>(idx.size()) < options.num_selected) {
      sel.members = idx;
      sel.selected.assign(idx.size(), true);
      sel.message = fmt::format("{} demonstration(s), fewer than n = {}: selection skipped",
                                idx.size(), options.num_selected);
      ++skipped;
      result.clusters.push_back(std::move(sel));
      continue;
    }
    std::vector<double> scores(idx.size());
    if (options.mode == "discrete") {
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
      for (int i : idx) {
        seqs.push_back(options.mode == "thesis" ? Eigen::MatrixXd(symbols.symbols[i].cast<double>())
                                                : symbols.spectra[i]);
      }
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
    ++trained;
    result.clusters.push_back(std::move(sel));
  }
  result.summary = fmt::format(
      "{} mode: {} frames per demo, codebooks of {} code words; {} cluster(s) trained, {} "
      "skipped (fewer than n = {})",
      options.mode, min_frames, alphabet.empty() ? 0 : alphabet[0], trained, skipped,
      options.num_selected);
  return result;
}

}  // namespace pbdvr::traj
