#include "pbdvr/hmm/init.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "pbdvr/hmm/inference.h"
#include "pbdvr/signal/vq.h"

namespace pbdvr::hmm::internal {
namespace {

// Segmental k-means converges in a handful of rounds; the cap only guards against a
// segmentation that keeps flipping between two equally good ones.
constexpr int kMaxSegmentalRounds = 10;
// Candidate run boundaries per sequence in ChangePointSegmentation (longer sequences are cut at
// multiples of a block of frames): bounds its cost to about Q * 2e6 operations per sequence.
constexpr Eigen::Index kMaxChangePoints = 2000;

// The frames of every state under a segmentation.
std::vector<Eigen::MatrixXd> FramesPerState(const std::vector<Eigen::MatrixXd>& sequences,
                                            const Segmentation& seg, int q) {
  std::vector<Eigen::Index> count(static_cast<size_t>(q), 0);
  for (const auto& s : seg) {
    for (int j : s) ++count[static_cast<size_t>(j)];
  }
  const Eigen::Index d = sequences[0].cols();
  std::vector<Eigen::MatrixXd> frames;
  for (int j = 0; j < q; ++j) frames.emplace_back(count[static_cast<size_t>(j)], d);
  std::fill(count.begin(), count.end(), 0);
  for (size_t k = 0; k < sequences.size(); ++k) {
    for (size_t t = 0; t < seg[k].size(); ++t) {
      const auto j = static_cast<size_t>(seg[k][t]);
      frames[j].row(count[j]++) = sequences[k].row(static_cast<Eigen::Index>(t));
    }
  }
  return frames;
}

// State j's mixture from its frames by k-means (weights = group sizes, variances = group
// variances). Fewer distinct frames than components: the extra components repeat a group (they
// then stay identical; the mixture is effectively smaller).
void FitState(int j, const Eigen::MatrixXd& pts, const HmmTrainOptions& options,
              const Eigen::RowVectorXd& floor, uint64_t seed, GaussianMixtureHmm* model) {
  const int m = model->num_mixtures, d = model->dim;
  const Eigen::RowVectorXd state_mean = pts.colwise().mean();
  const Eigen::RowVectorXd state_var =
      ((pts.rowwise() - state_mean).array().square().colwise().sum() /
       static_cast<double>(pts.rows()))
          .matrix()
          .cwiseMax(floor);
  const signal::KMeansResult km =
      signal::KMeans(pts, m, options.kmeans_attempts, 100, Rng::DeriveU64(seed, j));
  const int groups = static_cast<int>(km.centers.rows());
  Eigen::MatrixXd mu(m, d), var(m, d);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(groups);
  Eigen::MatrixXd sq = Eigen::MatrixXd::Zero(groups, d);
  for (Eigen::Index i = 0; i < pts.rows(); ++i) {
    const int l = km.labels[static_cast<size_t>(i)];
    count(l) += 1.0;
    sq.row(l) += (pts.row(i) - km.centers.row(l)).array().square().matrix();
  }
  for (int c = 0; c < m; ++c) {
    const int l = c % groups;
    mu.row(c) = km.centers.row(l);
    var.row(c) =
        count(l) > 1.0 ? Eigen::RowVectorXd((sq.row(l) / count(l)).cwiseMax(floor)) : state_var;
    int copies = 0;
    for (int c2 = 0; c2 < m; ++c2) copies += (c2 % groups) == l;
    model->weights(j, c) = count(l) / static_cast<double>(pts.rows()) / copies;
  }
  model->weights.row(j) /= model->weights.row(j).sum();
  model->means[static_cast<size_t>(j)] = std::move(mu);
  model->variances[static_cast<size_t>(j)] = std::move(var);
}

// Model fitted to a segmentation; states without frames keep their values in `model`.
void FitToSegments(const HmmTrainOptions& options, const std::vector<Eigen::MatrixXd>& sequences,
                   const Segmentation& seg, const Eigen::RowVectorXd& floor, uint64_t seed,
                   GaussianMixtureHmm* model) {
  const int q = model->num_states;
  const Topology topology = options.topology;
  model->prior = SegmentPrior(topology, q, seg);
  model->transmat = SegmentTransmat(topology, q, options.max_jump, seg);
  const std::vector<Eigen::MatrixXd> frames = FramesPerState(sequences, seg, q);
  for (int j = 0; j < q; ++j) {
    if (frames[static_cast<size_t>(j)].rows() > 0) {
      FitState(j, frames[static_cast<size_t>(j)], options, floor, seed, model);
    }
  }
}

double TotalLogLikelihood(const GaussianMixtureHmm& model,
                          const std::vector<Eigen::MatrixXd>& sequences) {
  double ll = 0.0;
  for (const auto& s : sequences) ll += LogLikelihood(model, s);
  return ll;
}

// Sums of the scaled frames of one group: count, sum and sum of squared norms.
struct Moments {
  double n = 0.0;
  Eigen::RowVectorXd sum;
  double sq = 0.0;
  void Add(const Eigen::RowVectorXd& x) {
    n += 1.0;
    sum += x;
    sq += x.squaredNorm();
  }
  // Sum of squared deviations from the group mean.
  double Cost() const { return n > 0.0 ? sq - sum.squaredNorm() / n : 0.0; }
};

Moments Join(const Moments& a, const Moments& b) { return {a.n + b.n, a.sum + b.sum, a.sq + b.sq}; }

// Per sequence and run [begin, end) of state s, the first frame of the run's second piece under
// its best cut (end when the run has one frame); adds the fall in cost to *gain.
struct Cut {
  size_t sequence;
  Eigen::Index at, end;
};

std::vector<Cut> BestCuts(const std::vector<Eigen::MatrixXd>& sequences, const Segmentation& seg,
                          int s, const Eigen::RowVectorXd& inv, double* gain) {
  std::vector<Cut> cuts;
  *gain = 0.0;
  for (size_t k = 0; k < seg.size(); ++k) {
    const auto n = static_cast<Eigen::Index>(seg[k].size());
    for (Eigen::Index a = 0; a < n;) {
      if (seg[k][static_cast<size_t>(a)] != s) {
        ++a;
        continue;
      }
      Eigen::Index b = a;
      while (b < n && seg[k][static_cast<size_t>(b)] == s) ++b;
      Moments whole{0.0, Eigen::RowVectorXd::Zero(inv.size()), 0.0};
      for (Eigen::Index t = a; t < b; ++t) whole.Add(sequences[k].row(t).cwiseProduct(inv));
      Moments left{0.0, Eigen::RowVectorXd::Zero(inv.size()), 0.0};
      double best = 0.0;
      Eigen::Index at = b;
      for (Eigen::Index c = a + 1; c < b; ++c) {
        left.Add(sequences[k].row(c - 1).cwiseProduct(inv));
        const Moments right{whole.n - left.n, whole.sum - left.sum, whole.sq - left.sq};
        const double fall = whole.Cost() - left.Cost() - right.Cost();
        if (fall > best) {
          best = fall;
          at = c;
        }
      }
      *gain += best;
      cuts.push_back({k, at, b});
      a = b;
    }
  }
  return cuts;
}

}  // namespace

std::optional<Segmentation> SplitMerge(const std::vector<Eigen::MatrixXd>& sequences,
                                       const Segmentation& segmentation, int num_states,
                                       Topology topology, const Eigen::RowVectorXd& scale,
                                       int rank) {
  const int q = num_states;
  if (q < 3 || rank < 0) return std::nullopt;
  const Eigen::RowVectorXd inv = scale.cwiseMax(1e-300).cwiseInverse().cwiseSqrt();
  std::vector<Moments> state(static_cast<size_t>(q),
                             Moments{0.0, Eigen::RowVectorXd::Zero(scale.size()), 0.0});
  for (size_t k = 0; k < segmentation.size(); ++k) {
    for (size_t t = 0; t < segmentation[k].size(); ++t) {
      state[static_cast<size_t>(segmentation[k][t])].Add(
          sequences[k].row(static_cast<Eigen::Index>(t)).cwiseProduct(inv));
    }
  }
  std::vector<double> gain(static_cast<size_t>(q));
  std::vector<std::vector<Cut>> cuts;
  for (int s = 0; s < q; ++s) cuts.push_back(BestCuts(sequences, segmentation, s, inv, &gain[s]));
  // (score, merged i, merged j > i, split s); ties in index order, so the ranking is fixed.
  std::vector<std::tuple<double, int, int, int>> moves;
  for (int i = 0; i < q; ++i) {
    for (int j = i + 1; j < q; ++j) {
      if (topology == Topology::kLeftRight && j != i + 1) continue;
      const double cost =
          Join(state[static_cast<size_t>(i)], state[static_cast<size_t>(j)]).Cost() -
          state[static_cast<size_t>(i)].Cost() - state[static_cast<size_t>(j)].Cost();
      for (int s = 0; s < q; ++s) {
        if (s == i || s == j || gain[static_cast<size_t>(s)] <= 0.0) continue;
        moves.emplace_back(gain[static_cast<size_t>(s)] - cost, i, j, s);
      }
    }
  }
  std::stable_sort(moves.begin(), moves.end(),
                   [](const auto& a, const auto& b) { return std::get<0>(a) > std::get<0>(b); });
  if (static_cast<size_t>(rank) >= moves.size()) return std::nullopt;
  const auto [score, mi, mj, ms] = moves[static_cast<size_t>(rank)];
  // New labels in the old order: j joins i, s is followed by its second piece.
  std::vector<int> first(static_cast<size_t>(q));
  int next = 0;
  for (int old = 0; old < q; ++old) {
    if (old == mj) continue;
    first[static_cast<size_t>(old)] = next;
    next += old == ms ? 2 : 1;
  }
  first[static_cast<size_t>(mj)] = first[static_cast<size_t>(mi)];
  Segmentation out = segmentation;
  for (auto& s : out) {
    for (int& label : s) label = first[static_cast<size_t>(label)];
  }
  for (const Cut& c : cuts[static_cast<size_t>(ms)]) {
    for (Eigen::Index t = c.at; t < c.end; ++t) ++out[c.sequence][static_cast<size_t>(t)];
  }
  return out;
}

Segmentation EvenSegmentation(const std::vector<Eigen::MatrixXd>& sequences, int num_states) {
  Segmentation seg;
  for (const auto& s : sequences) {
    const Eigen::Index n = s.rows();
    std::vector<int> states(static_cast<size_t>(n));
    for (Eigen::Index t = 0; t < n; ++t) {
      states[static_cast<size_t>(t)] = static_cast<int>((t * num_states) / n);
    }
    seg.push_back(std::move(states));
  }
  return seg;
}

Segmentation RandomSegmentation(const std::vector<Eigen::MatrixXd>& sequences, int num_states,
                                Rng& rng) {
  const int q = num_states;
  Eigen::Index shortest = sequences[0].rows();
  for (const auto& s : sequences) shortest = std::min(shortest, s.rows());
  // One draw for all sequences: how far durations follow the sequence length (0) or are the
  // same number of frames in every sequence, the remainder going to the last state (1), and a
  // relative length per state.
  const double absolute = rng.Uniform();
  std::vector<double> weight(static_cast<size_t>(q));
  double total = 0.0;
  for (double& w : weight) total += (w = rng.Uniform(0.25, 1.75));
  Segmentation seg;
  for (const auto& s : sequences) {
    const auto n = static_cast<double>(s.rows());
    const double span = (1.0 - absolute) * n + absolute * static_cast<double>(shortest);
    std::vector<int> states(static_cast<size_t>(s.rows()), q - 1);
    double edge = 0.0;
    Eigen::Index t = 0;
    for (int j = 0; j + 1 < q; ++j) {
      edge += span * weight[static_cast<size_t>(j)] / total;
      // At least one frame per state, and room left for the states after j.
      const Eigen::Index end = std::clamp<Eigen::Index>(
          static_cast<Eigen::Index>(std::lround(edge)), t + 1, s.rows() - (q - 1 - j));
      for (; t < end; ++t) states[static_cast<size_t>(t)] = j;
    }
    seg.push_back(std::move(states));
  }
  return seg;
}

Segmentation ChangePointSegmentation(const std::vector<Eigen::MatrixXd>& sequences, int num_states,
                                     const Eigen::RowVectorXd& scale) {
  const int q = num_states;
  const Eigen::RowVectorXd inv = scale.cwiseMax(1e-300).cwiseInverse().cwiseSqrt();
  Segmentation seg;
  for (const auto& s : sequences) {
    const Eigen::Index n = s.rows();
    // Runs start at multiples of `block` frames, so that a long sequence costs
    // O(Q kMaxChangePoints^2) rather than O(Q T^2); every run still has >= 1 frame.
    const Eigen::Index block = std::max<Eigen::Index>(
        1, std::min<Eigen::Index>((n + kMaxChangePoints - 1) / kMaxChangePoints, n / q));
    std::vector<Eigen::Index> at;  // candidate run boundaries, 0 .. n
    for (Eigen::Index t = 0; t < n; t += block) at.push_back(t);
    at.push_back(n);
    const auto p = static_cast<Eigen::Index>(at.size()) - 1;
    // Prefix sums of the scaled frames and of their squared norms: the cost of run [a, b) is
    // sum |x|^2 - |sum x|^2 / (b - a).
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(n + 1, s.cols());
    Eigen::VectorXd sq = Eigen::VectorXd::Zero(n + 1);
    for (Eigen::Index t = 0; t < n; ++t) {
      const Eigen::RowVectorXd x = s.row(t).cwiseProduct(inv);
      sum.row(t + 1) = sum.row(t) + x;
      sq(t + 1) = sq(t) + x.squaredNorm();
    }
    const auto cost = [&](Eigen::Index i, Eigen::Index k) {
      const Eigen::Index a = at[static_cast<size_t>(i)], b = at[static_cast<size_t>(k)];
      return sq(b) - sq(a) - (sum.row(b) - sum.row(a)).squaredNorm() / static_cast<double>(b - a);
    };
    // best(j, k): least cost of the frames before at[k] in j + 1 runs; cut(j, k): the index of
    // the boundary where the last of them starts.
    constexpr double kInf = std::numeric_limits<double>::infinity();
    Eigen::MatrixXd best = Eigen::MatrixXd::Constant(q, p + 1, kInf);
    Eigen::MatrixXi cut = Eigen::MatrixXi::Zero(q, p + 1);
    for (Eigen::Index k = 1; k <= p; ++k) best(0, k) = cost(0, k);
    for (int j = 1; j < q; ++j) {
      for (Eigen::Index k = j + 1; k <= p; ++k) {
        for (Eigen::Index i = j; i < k; ++i) {
          const double c = best(j - 1, i) + cost(i, k);
          if (c < best(j, k)) {
            best(j, k) = c;
            cut(j, k) = static_cast<int>(i);
          }
        }
      }
    }
    std::vector<int> states(static_cast<size_t>(n));
    Eigen::Index end = p;
    for (int j = q - 1; j >= 0; --j) {
      const Eigen::Index begin = j == 0 ? 0 : cut(j, end);
      for (Eigen::Index t = at[static_cast<size_t>(begin)]; t < at[static_cast<size_t>(end)]; ++t) {
        states[static_cast<size_t>(t)] = j;
      }
      end = begin;
    }
    seg.push_back(std::move(states));
  }
  return seg;
}

Eigen::MatrixXd SegmentTransmat(Topology topology, int num_states, int max_jump,
                                const Segmentation& segmentation) {
  const int q = num_states;
  Eigen::MatrixXd counts = Eigen::MatrixXd::Zero(q, q);
  double frames = 0.0;
  for (const auto& s : segmentation) {
    frames += static_cast<double>(s.size());
    for (size_t t = 1; t < s.size(); ++t) counts(s[t - 1], s[t]) += 1.0;
  }
  const double mean_duration = frames / static_cast<double>(segmentation.size()) / q;
  Eigen::MatrixXd a = counts + InitialTransmat(topology, q, max_jump, mean_duration);
  // Transitions the topology forbids (a Viterbi path never takes them) stay exactly zero.
  const Eigen::MatrixXd allowed = InitialTransmat(topology, q, max_jump, 2.0);
  for (Eigen::Index i = 0; i < q; ++i) {
    for (Eigen::Index j = 0; j < q; ++j) {
      if (allowed(i, j) == 0.0) a(i, j) = 0.0;
    }
    a.row(i) /= a.row(i).sum();
  }
  return a;
}

Eigen::VectorXd SegmentPrior(Topology topology, int num_states, const Segmentation& segmentation) {
  Eigen::VectorXd p = InitialPrior(topology, num_states);
  if (topology == Topology::kLeftRight) return p;
  for (const auto& s : segmentation) p(s[0]) += 1.0;  // one pseudo-count spread evenly
  return p / p.sum();
}

Start SegmentalKMeans(const HmmTrainOptions& options, const std::vector<Eigen::MatrixXd>& sequences,
                      Segmentation segmentation, const Eigen::RowVectorXd& floor, uint64_t seed,
                      int max_rounds) {
  const int q = options.num_states, m = options.num_mixtures;
  const int d = static_cast<int>(sequences[0].cols());
  GaussianMixtureHmm model;
  model.num_states = q;
  model.num_mixtures = m;
  model.dim = d;
  model.weights = Eigen::MatrixXd::Zero(q, m);
  model.means.assign(static_cast<size_t>(q), Eigen::MatrixXd::Zero(m, d));
  model.variances.assign(static_cast<size_t>(q), Eigen::MatrixXd::Ones(m, d));
  FitToSegments(options, sequences, segmentation, floor, seed, &model);
  Start best{model, TotalLogLikelihood(model, sequences)};
  for (int round = 0; round < std::min(max_rounds, kMaxSegmentalRounds); ++round) {
    Segmentation next;
    for (const auto& s : sequences) next.push_back(Viterbi(model, s).states);
    if (next == segmentation) break;
    segmentation = std::move(next);
    FitToSegments(options, sequences, segmentation, floor, seed, &model);
    const double ll = TotalLogLikelihood(model, sequences);
    if (ll > best.loglik) best = {model, ll};
  }
  return best;
}

}  // namespace pbdvr::hmm::internal
