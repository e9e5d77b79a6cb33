#include "pbdvr/hmm/train.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/core/random.h"
#include "pbdvr/hmm/inference.h"
#include "pbdvr/hmm/init.h"

namespace pbdvr::hmm {
namespace {

// Below this expected count a component or state is treated as unvisited (keeps its values).
constexpr double kMinOccupancy = 1e-10;

bool Converged(double previous, double current, double tolerance) {
  if (!std::isfinite(previous) || !std::isfinite(current)) return false;
  const double avg = (std::abs(current) + std::abs(previous) + 1e-300) / 2.0;
  return std::abs(current - previous) / avg < tolerance;
}

template <class Matrix>
void CheckSequences(const std::vector<Matrix>& sequences, int min_length, const char* what) {
  if (sequences.empty()) Fail("{}: no training sequence", what);
  const Eigen::Index cols = sequences[0].cols();
  if (cols == 0) Fail("{}: sequences have no observation column", what);
  for (size_t k = 0; k < sequences.size(); ++k) {
    const auto& s = sequences[k];
    if (s.cols() != cols) {
      Fail("{}: sequence {} has {} columns, sequence 0 has {}", what, k, s.cols(), cols);
    }
    if (s.rows() == 0) Fail("{}: sequence {} is empty", what, k);
    if (s.rows() < min_length) {
      Fail("{}: sequence {} has {} frames, fewer than the {} states", what, k, s.rows(),
           min_length);
    }
    if constexpr (std::is_same_v<typename Matrix::Scalar, double>) {
      for (Eigen::Index t = 0; t < s.rows(); ++t) {
        if (!s.row(t).allFinite()) {
          Fail("{}: sequence {} frame {} holds a non-finite value", what, k, t);
        }
      }
    }
  }
}

// Variance of every dimension over all training frames.
Eigen::RowVectorXd PooledVariance(const std::vector<Eigen::MatrixXd>& sequences) {
  const Eigen::Index dim = sequences[0].cols();
  Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(dim), sq = sum;
  double n = 0.0;
  const Eigen::RowVectorXd ref = sequences[0].row(0);  // shift for numerical stability
  for (const auto& s : sequences) {
    for (Eigen::Index t = 0; t < s.rows(); ++t) {
      const Eigen::RowVectorXd d = s.row(t) - ref;
      sum += d;
      sq += d.cwiseProduct(d);
      n += 1.0;
    }
  }
  const Eigen::RowVectorXd mean = sum / n;
  return (sq / n - mean.cwiseProduct(mean)).cwiseMax(0.0);
}

// Noise variance of every dimension from first differences, E[(o_t+1 - o_t)^2] / 2: for a
// signal that moves slowly against its noise (many frames per state) this is the within-state
// variance, which the pooled variance overstates along the directions the data travels.
Eigen::RowVectorXd DifferenceVariance(const std::vector<Eigen::MatrixXd>& sequences) {
  Eigen::RowVectorXd sq = Eigen::RowVectorXd::Zero(sequences[0].cols());
  double n = 0.0;
  for (const auto& s : sequences) {
    for (Eigen::Index t = 1; t < s.rows(); ++t) {
      sq += (s.row(t) - s.row(t - 1)).cwiseAbs2();
      n += 1.0;
    }
  }
  return n > 0.0 ? Eigen::RowVectorXd(sq / (2.0 * n)) : Eigen::RowVectorXd(sq);
}

// Effective variance floor per dimension (train.h).
Eigen::RowVectorXd VarianceFloor(const HmmTrainOptions& options,
                                 const std::vector<Eigen::MatrixXd>& sequences) {
  return (options.relative_variance_floor * PooledVariance(sequences))
      .cwiseMax(options.variance_floor);
}

int SegmentState(Eigen::Index t, Eigen::Index length, int num_states) {
  return static_cast<int>((t * num_states) / length);
}

// Expected counts of one E-step over all sequences.
struct GmmStats {
  double loglik = 0.0;
  Eigen::VectorXd prior;
  Eigen::MatrixXd trans;
  Eigen::MatrixXd occ;                  // Q x M
  std::vector<Eigen::MatrixXd> sum_x;   // Q x (M x D): sum resp * (o - mu_old)
  std::vector<Eigen::MatrixXd> sum_xx;  // Q x (M x D): sum resp * (o - mu_old)^2
};

GmmStats GmmEStep(const GaussianMixtureHmm& model, const std::vector<Eigen::MatrixXd>& sequences) {
  const int q = model.num_states, m = model.num_mixtures, d = model.dim;
  GmmStats st;
  st.prior = Eigen::VectorXd::Zero(q);
  st.trans = Eigen::MatrixXd::Zero(q, q);
  st.occ = Eigen::MatrixXd::Zero(q, m);
  st.sum_x.assign(static_cast<size_t>(q), Eigen::MatrixXd::Zero(m, d));
  st.sum_xx.assign(static_cast<size_t>(q), Eigen::MatrixXd::Zero(m, d));
  for (size_t k = 0; k < sequences.size(); ++k) {
    const auto& obs = sequences[k];
    const Eigen::MatrixXd log_b = model.LogEmissions(obs);
    const ForwardBackwardResult fb = ForwardBackward(model.prior, model.transmat, log_b);
    if (!std::isfinite(fb.loglik)) {
      Fail("Baum-Welch: training sequence {} has probability 0 under the model", k);
    }
    st.loglik += fb.loglik;
    st.prior += fb.gamma.row(0).transpose();
    st.trans += fb.xi_sum;
    for (int j = 0; j < q; ++j) {
      const Eigen::MatrixXd comp = model.LogComponentDensities(j, obs);
      const auto& mu = model.means[static_cast<size_t>(j)];
      for (Eigen::Index t = 0; t < obs.rows(); ++t) {
        const double g = fb.gamma(t, j);
        if (g <= 0.0) continue;
        for (int c = 0; c < m; ++c) {
          const double r = g * std::exp(comp(t, c) - log_b(t, j));
          if (!(r > 0.0)) continue;
          const Eigen::RowVectorXd diff = obs.row(t) - mu.row(c);
          st.occ(j, c) += r;
          st.sum_x[static_cast<size_t>(j)].row(c) += r * diff;
          st.sum_xx[static_cast<size_t>(j)].row(c) += r * diff.cwiseProduct(diff);
        }
      }
    }
  }
  return st;
}

void NormaliseRowsKeepingEmpty(const Eigen::MatrixXd& counts, Eigen::MatrixXd* target) {
  for (Eigen::Index i = 0; i < counts.rows(); ++i) {
    const double s = counts.row(i).sum();
    if (s > kMinOccupancy) target->row(i) = counts.row(i) / s;
  }
}

void GmmMStep(const GmmStats& st, size_t num_sequences, const Eigen::RowVectorXd& floor,
              double min_variance_occupancy, GaussianMixtureHmm* model) {
  model->prior = st.prior / static_cast<double>(num_sequences);
  model->prior /= model->prior.sum();
  NormaliseRowsKeepingEmpty(st.trans, &model->transmat);
  NormaliseRowsKeepingEmpty(st.occ, &model->weights);
  for (int j = 0; j < model->num_states; ++j) {
    auto& mu = model->means[static_cast<size_t>(j)];
    auto& var = model->variances[static_cast<size_t>(j)];
    for (int c = 0; c < model->num_mixtures; ++c) {
      const double n = st.occ(j, c);
      if (n <= kMinOccupancy) continue;
      // Moments about the old mean: var = E[(o - mu_old)^2] - (mu_new - mu_old)^2.
      const Eigen::RowVectorXd shift = st.sum_x[static_cast<size_t>(j)].row(c) / n;
      const Eigen::RowVectorXd v =
          st.sum_xx[static_cast<size_t>(j)].row(c) / n - shift.cwiseProduct(shift);
      mu.row(c) += shift;
      // Too few frames' worth to estimate a spread (train.h): the mean moves, the variance
      // stays (a component on one frame would otherwise shrink onto it, down to the floor).
      if (n < min_variance_occupancy) continue;
      var.row(c) = v.cwiseMax(floor);
    }
  }
}

std::string Summary(const char* kind, int q, Topology topology, size_t sequences, int iterations,
                    TrainStatus status, double loglik) {
  return fmt::format(
      "trained a {}-state {} {} HMM on {} sequences: {} after {} iterations, "
      "total log-likelihood {:.6g}",
      q, ToString(topology), kind, sequences,
      status == TrainStatus::kConverged ? "converged" : "stopped at the cap", iterations, loglik);
}

// Discrete models -------------------------------------------------------------------------

struct DiscreteStats {
  double loglik = 0.0;
  Eigen::VectorXd prior;
  Eigen::MatrixXd trans;
  std::vector<Eigen::MatrixXd> counts;  // per stream Q x L_s
};

DiscreteStats DiscreteEStep(const DiscreteHmm& model,
                            const std::vector<Eigen::MatrixXi>& sequences) {
  const int q = model.num_states;
  DiscreteStats st;
  st.prior = Eigen::VectorXd::Zero(q);
  st.trans = Eigen::MatrixXd::Zero(q, q);
  for (int s = 0; s < model.num_streams(); ++s) {
    st.counts.push_back(Eigen::MatrixXd::Zero(q, model.num_symbols[static_cast<size_t>(s)]));
  }
  for (size_t k = 0; k < sequences.size(); ++k) {
    const auto& obs = sequences[k];
    const ForwardBackwardResult fb =
        ForwardBackward(model.prior, model.transmat, model.LogEmissions(obs));
    if (!std::isfinite(fb.loglik)) {
      Fail("Baum-Welch: training sequence {} has probability 0 under the model", k);
    }
    st.loglik += fb.loglik;
    st.prior += fb.gamma.row(0).transpose();
    st.trans += fb.xi_sum;
    for (int s = 0; s < model.num_streams(); ++s) {
      for (Eigen::Index t = 0; t < obs.rows(); ++t) {
        st.counts[static_cast<size_t>(s)].col(obs(t, s)) += fb.gamma.row(t).transpose();
      }
    }
  }
  return st;
}

void ApplyProbabilityFloor(double floor, Eigen::MatrixXd* e) {
  if (floor <= 0.0) return;
  for (Eigen::Index j = 0; j < e->rows(); ++j) {
    e->row(j) = e->row(j).cwiseMax(floor);
    e->row(j) /= e->row(j).sum();
  }
}

void DiscreteMStep(const DiscreteStats& st, size_t num_sequences, double floor,
                   DiscreteHmm* model) {
  model->prior = st.prior / static_cast<double>(num_sequences);
  model->prior /= model->prior.sum();
  NormaliseRowsKeepingEmpty(st.trans, &model->transmat);
  for (int s = 0; s < model->num_streams(); ++s) {
    NormaliseRowsKeepingEmpty(st.counts[static_cast<size_t>(s)],
                              &model->emissions[static_cast<size_t>(s)]);
    ApplyProbabilityFloor(floor, &model->emissions[static_cast<size_t>(s)]);
  }
}

}  // namespace

std::string HmmTrainOptions::Check() const {
  if (num_states < 1) return "states must be >= 1";
  if (num_mixtures < 1) return "mixtures must be >= 1";
  if (ToString(topology).empty()) return "topology must be leftright or ergodic";
  if (max_jump < 1) return "max_jump must be >= 1";
  if (max_iterations < 0) return "max_iterations must be >= 0";
  if (!std::isfinite(tolerance) || tolerance < 0.0) return "tolerance must be >= 0";
  if (!std::isfinite(variance_floor) || variance_floor <= 0.0) {
    return "variance_floor must be > 0";
  }
  if (!std::isfinite(relative_variance_floor) || relative_variance_floor < 0.0) {
    return "relative_variance_floor must be >= 0";
  }
  if (!std::isfinite(min_variance_occupancy) || min_variance_occupancy < 0.0) {
    return "min_variance_occupancy must be >= 0";
  }
  if (!std::isfinite(probability_floor) || probability_floor < 0.0 || probability_floor >= 1.0) {
    return "probability_floor must be in [0, 1)";
  }
  if (kmeans_attempts < 1) return "kmeans_attempts must be >= 1";
  if (restarts < 1) return "restarts must be >= 1";
  if (split_merge < 0) return "split_merge must be >= 0";
  return {};
}

void HmmTrainOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.Add(section, "states", &num_states, "number of hidden states Q (thesis: 10)");
  registry.Add(section, "mixtures", &num_mixtures, "Gaussian components M per state (thesis: 2)");
  registry.AddEnum(section, "topology", &topology, kTopologyNames,
                   "left-right (Bakis) or fully connected transitions");
  registry.Add(section, "max_jump", &max_jump,
               "left-right: largest forward jump i -> i+max_jump (1 = next state only)");
  registry.Add(section, "max_iterations", &max_iterations, "cap on Baum-Welch iterations");
  registry.Add(section, "tolerance", &tolerance,
               "stop when the total log-likelihood changes by less than this (relative)");
  registry.Add(section, "variance_floor", &variance_floor,
               "absolute lower bound on every variance (observation units squared)");
  registry.Add(section, "relative_variance_floor", &relative_variance_floor,
               "lower bound on variances as a fraction of the pooled data variance");
  registry.Add(section, "min_variance_occupancy", &min_variance_occupancy,
               "Gaussian mixtures: a component's variance is re-estimated only from at least "
               "this many expected frames (0 = always)");
  registry.Add(section, "probability_floor", &probability_floor,
               "discrete models: lower bound on emission probabilities (0 = plain ML)");
  registry.Add(section, "kmeans_attempts", &kmeans_attempts,
               "k-means restarts in the mixture initialisation");
  registry.Add(section, "restarts", &restarts,
               "Gaussian mixtures: Baum-Welch runs from different segmentations and seeds, the "
               "best training likelihood kept (1 = the even segmental k-means start only)");
  registry.Add(section, "split_merge", &split_merge,
               "Gaussian mixtures: split-and-merge moves (merge two states, cut one in two) "
               "tried on the best run, kept when it trains better (0 = none)");
  registry.Add(section, "random_seed", &random_seed,
               "seed of the starts (random segmentations and k-means)");
}

namespace {

// The Baum-Welch iteration both emission kinds share: re-estimate (M), score (E), until the
// gain in log-likelihood falls below the tolerance or the iterations run out.
template <typename Result, typename Model, typename EStep, typename MStep>
Result IterateBaumWelch(const HmmTrainOptions& options, Model model, const EStep& e_step,
                        const MStep& m_step, bool show_progress = true) {
  Result result;
  auto st = e_step(model);
  result.loglik_history.push_back(st.loglik);
  // Progress is one terminal line: only for a run on the calling thread, not inside workers.
  std::optional<Progress> progress;
  if (show_progress) progress.emplace("Baum-Welch", static_cast<size_t>(options.max_iterations));
  for (int it = 1; it <= options.max_iterations; ++it) {
    m_step(st, &model);
    st = e_step(model);
    result.loglik_history.push_back(st.loglik);
    result.iterations = it;
    if (progress) progress->Tick();
    if (Converged(result.loglik_history[static_cast<size_t>(it - 1)], st.loglik,
                  options.tolerance)) {
      result.status = TrainStatus::kConverged;
      break;
    }
  }
  result.model = std::move(model);
  result.message = result.status == TrainStatus::kConverged
                       ? ""
                       : fmt::format("no convergence within {} iterations", options.max_iterations);
  return result;
}

// Split and merge (init.h) on the kept run: from its Viterbi segmentation, merge two states and
// cut a third in two, fit one k-means per state (no segmental rounds: they mostly undo the
// move) and run Baum-Welch; keep the run if it trains better, else try the next-ranked move.
// On left-right data a local optimum typically spends several states on the long rest at the
// end and one state on several moving ones, which Baum-Welch alone never undoes. Moves are tried
// kMovesPerRound at a time (in parallel; the better improving one wins, ties to the better
// rank), each for kTrialIterations, and only the winner is run on (to max_iterations in all): a
// rejected move costs a few iterations, not a whole run. Each tried move has its own seed, so the
// result does not depend on the thread count.
constexpr int kMovesPerRound = 2;
constexpr int kTrialIterations = 5;

template <typename BaumWelch>
void SplitAndMerge(const HmmTrainOptions& options, const std::vector<Eigen::MatrixXd>& sequences,
                   const Eigen::RowVectorXd& floor, const Eigen::RowVectorXd& noise,
                   size_t first_stream, const BaumWelch& baum_welch, GmmTrainResult* result) {
  const Topology topology = options.topology;
  int rank = 0;
  for (int tried = 0; tried < options.split_merge;) {
    internal::Segmentation seg;
    for (const auto& s : sequences) seg.push_back(Viterbi(result->model, s).states);
    const int batch = std::min(kMovesPerRound, options.split_merge - tried);
    std::vector<std::optional<GmmTrainResult>> trials(static_cast<size_t>(batch));
    ParallelFor(static_cast<size_t>(batch), [&](size_t b) {
      std::optional<internal::Segmentation> moved = internal::SplitMerge(
          sequences, seg, options.num_states, topology, noise, rank + static_cast<int>(b));
      if (!moved) return;
      Rng rng = Rng::Derive(options.random_seed, first_stream + static_cast<size_t>(tried) + b);
      const internal::Start s = internal::SegmentalKMeans(options, sequences, std::move(*moved),
                                                          floor, rng.NextU64(), /*max_rounds=*/0);
      trials[b] = baum_welch(s.model, std::min(kTrialIterations, options.max_iterations));
    });
    tried += batch;
    std::optional<size_t> win;
    for (size_t b = 0; b < trials.size(); ++b) {
      if (!trials[b]) continue;
      const double ll = trials[b]->loglik_history.back();
      if (ll > (win ? trials[*win]->loglik_history.back() : result->loglik_history.back())) win = b;
    }
    if (!trials[0]) break;  // no move of this rank: none further either
    if (!win) {
      rank += batch;
      continue;
    }
    GmmTrainResult run = std::move(*trials[*win]);
    if (run.status != TrainStatus::kConverged) {
      GmmTrainResult rest = baum_welch(run.model, options.max_iterations - run.iterations);
      run.loglik_history.insert(run.loglik_history.end(), rest.loglik_history.begin() + 1,
                                rest.loglik_history.end());
      run.iterations += rest.iterations;
      run.status = rest.status;
      run.model = std::move(rest.model);
      run.message =
          run.status == TrainStatus::kConverged
              ? ""
              : fmt::format("no convergence within {} iterations", options.max_iterations);
    }
    run.moves = result->moves + 1;
    *result = std::move(run);
    rank = 0;
  }
}

}  // namespace

GmmTrainResult RefineGmmHmm(const HmmTrainOptions& options, GaussianMixtureHmm model,
                            const std::vector<Eigen::MatrixXd>& sequences) {
  if (std::string why = options.Check(); !why.empty()) Fail("HMM training: {}", why);
  if (std::string why = model.Validate(); !why.empty()) Fail("HMM training: bad model: {}", why);
  CheckSequences(sequences, 1, "HMM training");
  if (sequences[0].cols() != model.dim) {
    Fail("HMM training: sequences have {} columns, the model has dim {}", sequences[0].cols(),
         model.dim);
  }
  const Eigen::RowVectorXd floor = VarianceFloor(options, sequences);
  auto result = IterateBaumWelch<GmmTrainResult>(
      options, std::move(model),
      [&](const GaussianMixtureHmm& m) { return GmmEStep(m, sequences); },
      [&](const GmmStats& st, GaussianMixtureHmm* m) {
        GmmMStep(st, sequences.size(), floor, options.min_variance_occupancy, m);
      });
  result.summary =
      Summary("Gaussian-mixture", result.model.num_states, options.topology, sequences.size(),
              result.iterations, result.status, result.loglik_history.back());
  return result;
}

GmmTrainResult TrainGmmHmm(const HmmTrainOptions& options,
                           const std::vector<Eigen::MatrixXd>& sequences) {
  if (std::string why = options.Check(); !why.empty()) Fail("HMM training: {}", why);
  CheckSequences(sequences, options.num_states, "HMM training");
  const Eigen::RowVectorXd floor = VarianceFloor(options, sequences);
  const Eigen::RowVectorXd noise = DifferenceVariance(sequences).cwiseMax(floor);
  const auto starts = static_cast<size_t>(options.restarts);
  std::vector<internal::Start> start(starts);
  std::vector<GmmTrainResult> runs(starts);
  const auto baum_welch = [&](const GaussianMixtureHmm& model, int max_iterations) {
    HmmTrainOptions o = options;
    o.max_iterations = max_iterations;
    return IterateBaumWelch<GmmTrainResult>(
        o, model, [&](const GaussianMixtureHmm& m) { return GmmEStep(m, sequences); },
        [&](const GmmStats& st, GaussianMixtureHmm* m) {
          GmmMStep(st, sequences.size(), floor, options.min_variance_occupancy, m);
        },
        /*show_progress=*/false);
  };
  ParallelFor(starts, [&](size_t r) {
    // Each start has its own stream, so it is the same whatever thread runs it.
    Rng rng = Rng::Derive(options.random_seed, r);
    internal::Segmentation seg =
        r == 0   ? internal::EvenSegmentation(sequences, options.num_states)
        : r == 1 ? internal::ChangePointSegmentation(sequences, options.num_states, noise)
                 : internal::RandomSegmentation(sequences, options.num_states, rng);
    start[r] = internal::SegmentalKMeans(options, sequences, std::move(seg), floor, rng.NextU64());
    runs[r] = baum_welch(start[r].model, options.max_iterations);
  });
  size_t best = 0;
  for (size_t r = 1; r < starts; ++r) {
    if (runs[r].loglik_history.back() > runs[best].loglik_history.back()) best = r;
  }
  std::vector<double> finals;
  for (const auto& r : runs) finals.push_back(r.loglik_history.back());
  GmmTrainResult result = std::move(runs[best]);
  SplitAndMerge(options, sequences, floor, noise, starts, baum_welch, &result);
  result.start = static_cast<int>(best);
  result.start_loglik = start[0].loglik;
  result.final_loglik_per_start = std::move(finals);
  // Baum-Welch never lowers the likelihood in exact arithmetic; should rounding (or the
  // variance floor) still leave every run below the segmental k-means start, return that.
  if (!(result.loglik_history.back() >= start[0].loglik)) {
    result.model = start[0].model;
    result.loglik_history = {start[0].loglik};
    result.iterations = 0;
    result.start = 0;
    result.moves = 0;
  }
  result.summary =
      Summary("Gaussian-mixture", result.model.num_states, options.topology, sequences.size(),
              result.iterations, result.status, result.loglik_history.back()) +
      (starts > 1 ? fmt::format(" (best of {} starts: start {})", starts, result.start) : "") +
      (result.moves > 0 ? fmt::format(" after {} split-and-merge move(s)", result.moves) : "");
  return result;
}

DiscreteTrainResult RefineDiscreteHmm(const HmmTrainOptions& options, DiscreteHmm model,
                                      const std::vector<Eigen::MatrixXi>& sequences) {
  if (std::string why = options.Check(); !why.empty()) Fail("HMM training: {}", why);
  if (std::string why = model.Validate(); !why.empty()) Fail("HMM training: bad model: {}", why);
  CheckSequences(sequences, 1, "HMM training");
  auto result = IterateBaumWelch<DiscreteTrainResult>(
      options, std::move(model), [&](const DiscreteHmm& m) { return DiscreteEStep(m, sequences); },
      [&](const DiscreteStats& st, DiscreteHmm* m) {
        DiscreteMStep(st, sequences.size(), options.probability_floor, m);
      });
  result.summary = Summary("discrete", result.model.num_states, options.topology, sequences.size(),
                           result.iterations, result.status, result.loglik_history.back());
  return result;
}

DiscreteTrainResult TrainDiscreteHmm(const HmmTrainOptions& options,
                                     const std::vector<Eigen::MatrixXi>& sequences,
                                     std::vector<int> num_symbols) {
  if (std::string why = options.Check(); !why.empty()) Fail("HMM training: {}", why);
  CheckSequences(sequences, options.num_states, "HMM training");
  const int streams = static_cast<int>(sequences[0].cols());
  if (num_symbols.empty()) {
    num_symbols.assign(static_cast<size_t>(streams), 1);
    for (const auto& s : sequences) {
      for (int c = 0; c < streams; ++c) {
        num_symbols[static_cast<size_t>(c)] =
            std::max(num_symbols[static_cast<size_t>(c)], s.col(c).maxCoeff() + 1);
      }
    }
  }
  if (static_cast<int>(num_symbols.size()) != streams) {
    Fail("HMM training: {} alphabet sizes given for {} streams", num_symbols.size(), streams);
  }
  for (size_t k = 0; k < sequences.size(); ++k) {
    for (int c = 0; c < streams; ++c) {
      const int lo = sequences[k].col(c).minCoeff(), hi = sequences[k].col(c).maxCoeff();
      if (lo < 0 || hi >= num_symbols[static_cast<size_t>(c)]) {
        Fail("HMM training: sequence {} stream {} has symbols outside 0..{}", k, c,
             num_symbols[static_cast<size_t>(c)] - 1);
      }
    }
  }
  const int q = options.num_states;
  const Topology topology = options.topology;
  DiscreteHmm model;
  model.num_states = q;
  model.num_symbols = num_symbols;
  model.prior = InitialPrior(topology, q);
  double total = 0.0;
  for (const auto& s : sequences) total += static_cast<double>(s.rows());
  model.transmat = InitialTransmat(topology, q, options.max_jump,
                                   total / static_cast<double>(sequences.size()) / q);
  for (int c = 0; c < streams; ++c) {
    Eigen::MatrixXd counts = Eigen::MatrixXd::Zero(q, num_symbols[static_cast<size_t>(c)]);
    for (const auto& s : sequences) {
      for (Eigen::Index t = 0; t < s.rows(); ++t) {
        counts(SegmentState(t, s.rows(), q), s(t, c)) += 1.0;
      }
    }
    for (int j = 0; j < q; ++j) counts.row(j) /= counts.row(j).sum();
    ApplyProbabilityFloor(options.probability_floor, &counts);
    model.emissions.push_back(std::move(counts));
  }
  return RefineDiscreteHmm(options, std::move(model), sequences);
}

std::string_view ToString(TrainStatus status) {
  switch (status) {
    case TrainStatus::kConverged:
      return "converged";
    case TrainStatus::kMaxIterations:
      return "max_iterations";
  }
  return {};
}

}  // namespace pbdvr::hmm
