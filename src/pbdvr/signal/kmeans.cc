#include "pbdvr/signal/kmeans.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"

namespace pbdvr::signal {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
constexpr double kInf = std::numeric_limits<double>::infinity();
typedef double V8d __attribute__((vector_size(64)));
typedef long long V8l __attribute__((vector_size(64)));

// No a * b + c fused into one rounding in the distance kernels (an FMA clone would otherwise
// give other sums than the default clone): GCC's optimize attribute, which clang ignores with
// a warning; clang takes `#pragma clang fp contract(off)` at the top of the body instead.
#if defined(__clang__)
#define PBDVR_KMEANS_NO_CONTRACT
#else
#define PBDVR_KMEANS_NO_CONTRACT , optimize("fp-contract=off")
#endif

// A bound proves that the assigned centre stays nearest only when it wins by this relative
// margin: rounding in the bounds is ~1e-13 after hundreds of updates, far below it.
constexpr double kMargin = 1e-9;

bool ProvablyNearest(double upper, double lower) {
  return std::isinf(lower) || lower - upper > kMargin * (lower + upper);
}

// d2[i] = min(d2[i], SquaredDistance(point i, c)) over column-major points (n x dim):
// vectorised across points, each point's sum still in coordinate order.
__attribute__((target_clones("default", "avx2", "avx512f") PBDVR_KMEANS_NO_CONTRACT)) void
UpdateNearest(const double* x, Eigen::Index n, int dim, const double* c, double* d2) {
#if defined(__clang__)
#pragma clang fp contract(off)
#endif
  constexpr Eigen::Index kChunk = 256;
  double acc[kChunk];
  for (Eigen::Index first = 0; first < n; first += kChunk) {
    const Eigen::Index len = std::min(kChunk, n - first);
    for (Eigen::Index i = 0; i < len; ++i) acc[i] = 0.0;
    for (int col = 0; col < dim; ++col) {
      const double* xc = x + col * n + first;
      const double cc = c[col];
      for (Eigen::Index i = 0; i < len; ++i) {
        const double diff = xc[i] - cc;
        acc[i] += diff * diff;
      }
    }
    for (Eigen::Index i = 0; i < len; ++i) d2[first + i] = std::min(d2[first + i], acc[i]);
  }
}

void Transpose(const RowMatrix& centers, std::vector<double>* ct) {
  const Eigen::Index k = centers.rows(), dim = centers.cols();
  ct->resize(static_cast<size_t>(k * dim));
  for (Eigen::Index j = 0; j < k; ++j) {
    for (Eigen::Index c = 0; c < dim; ++c) (*ct)[static_cast<size_t>(c * k + j)] = centers(j, c);
  }
}

// sums[label i] += row i of x (n x dim, row-major), in point order: each coordinate's sum is
// its own sequence of additions, so any vector width gives the same bits.
__attribute__((target_clones("default", "avx2", "avx512f"))) void AccumulateRows(
    const double* x, Eigen::Index n, Eigen::Index dim, const int* labels, double* sums,
    int* counts) {
  for (Eigen::Index i = 0; i < n; ++i) {
    const int l = labels[i];
    double* sum = sums + l * dim;
    const double* xi = x + i * dim;
    for (Eigen::Index c = 0; c < dim; ++c) sum[c] += xi[c];
    ++counts[l];
  }
}

// Means of the points of each label; a centre without points keeps its previous place.
RowMatrix Means(const RowMatrix& x, const std::vector<int>& labels, const RowMatrix& previous) {
  const Eigen::Index dim = x.cols();
  RowMatrix sums = RowMatrix::Zero(previous.rows(), dim);
  std::vector<int> counts(static_cast<size_t>(previous.rows()), 0);
  AccumulateRows(x.data(), x.rows(), dim, labels.data(), sums.data(), counts.data());
  for (Eigen::Index j = 0; j < sums.rows(); ++j) {
    const int count = counts[static_cast<size_t>(j)];
    if (count > 0) {
      sums.row(j) /= static_cast<double>(count);
    } else {
      sums.row(j) = previous.row(j);
    }
  }
  return sums;
}

}  // namespace

double SquaredDistance(const double* a, const double* b, int dim) {
  double sum = 0.0;
  for (int c = 0; c < dim; ++c) {
    const double diff = a[c] - b[c];
    sum += diff * diff;
  }
  return sum;
}

namespace {

// DistancesToCenters for `k` centres of a column-by-column table whose columns are `stride`
// apart: ct[c * stride + j] (a run of centres out of a longer table).
__attribute__((target_clones("default", "avx2", "avx512f") PBDVR_KMEANS_NO_CONTRACT)) void
DistancesToRun(const double* x, const double* ct, int k, ptrdiff_t stride, int dim, double* out) {
#if defined(__clang__)
#pragma clang fp contract(off)
#endif
  // Eight centres at a time, their sums held in one vector (GCC's generic vectors: one
  // AVX-512 register, or two or four narrower ones in the other clones).
  int j = 0;
  for (; j + 8 <= k; j += 8) {
    V8d acc = {};
    for (int c = 0; c < dim; ++c) {
      V8d row;
      std::memcpy(&row, ct + c * stride + j, sizeof row);
      const V8d diff = x[c] - row;
      acc += diff * diff;
    }
    std::memcpy(out + j, &acc, sizeof acc);
  }
  for (; j < k; ++j) {
    double sum = 0.0;
    for (int c = 0; c < dim; ++c) {
      const double diff = x[c] - ct[c * stride + j];
      sum += diff * diff;
    }
    out[j] = sum;
  }
}

}  // namespace

void DistancesToCenters(const double* x, const double* ct, int k, int dim, double* out) {
  DistancesToRun(x, ct, k, k, dim, out);
}

__attribute__((target_clones("default", "avx2", "avx512f"))) int ArgMin(const double* values, int k,
                                                                        double* second) {
  // The two smallest values and the first index of the smallest in one pass (min is exact in
  // any order): each of eight lanes keeps its two smallest (a repeated value counts twice)
  // and where its smallest first came; the two smallest of all are among the lanes' ones.
  // The second smallest of the multiset is the smallest value at any other index, which is
  // what the bounds need.
  V8d lo = kInf - V8d{}, hi = lo;
  V8l at = V8l{} - 1, index = {0, 1, 2, 3, 4, 5, 6, 7};
  int j = 0;
  for (; j + 8 <= k; j += 8, index += 8) {
    V8d v;
    std::memcpy(&v, values + j, sizeof v);
    const V8l less = v < lo;
    const V8d out = less ? lo : v;  // the larger of v and lo
    lo = less ? v : lo;
    at = less ? index : at;
    hi = out < hi ? out : hi;
  }
  // Across the lanes without branches: the smallest, the first index where it occurs, and
  // the smallest of the rest (the lanes' second ones, and the other lanes' smallest).
  double best_v = kInf, second_v = kInf;
  for (int l = 0; l < 8; ++l) best_v = std::min(best_v, lo[l]);
  int best = std::numeric_limits<int>::max(), ties = 0;
  for (int l = 0; l < 8; ++l) {
    const bool is_best = lo[l] == best_v;
    best = is_best ? std::min(best, static_cast<int>(at[l])) : best;
    ties += is_best;
    second_v = std::min(second_v, std::min(hi[l], is_best ? kInf : lo[l]));
  }
  if (ties > 1) second_v = best_v;
  // No finite value in the lanes: index 0 if there were lanes (the first of equal values),
  // else the tail decides.
  if (best_v == kInf) best = j > 0 ? 0 : -1;
  auto insert = [&](double v, int i) {
    if (v < best_v || (v == best_v && best < 0)) {
      second_v = best < 0 && v == best_v ? second_v : best_v;
      best_v = v;
      best = i;
    } else if (v < second_v || v == best_v) {
      second_v = std::min(second_v, v);
    }
  };
  for (; j < k; ++j) insert(values[j], j);
  if (second) *second = second_v;
  return std::max(best, 0);  // every value infinite: the first, as the plain scan
}

namespace {

// Half the distance from each centre to its nearest other centre: a point closer than that
// to its own centre cannot be nearer to any other. One centre against all (`ct`: the centres
// column by column) through the vectorised kernel, which gives SquaredDistance's bits; the
// smallest squared distance gives the smallest half distance (sqrt is monotone).
std::vector<double> HalfSeparations(const RowMatrix& c, const std::vector<double>& ct) {
  const int k = static_cast<int>(c.rows()), dim = static_cast<int>(c.cols());
  std::vector<double> s(static_cast<size_t>(k), kInf), d(static_cast<size_t>(k));
  if (k < 2) return s;
  for (int a = 0; a < k; ++a) {
    DistancesToCenters(c.row(a).data(), ct.data(), k, dim, d.data());
    d[static_cast<size_t>(a)] = kInf;
    double nearest = kInf;
    for (double v : d) nearest = std::min(nearest, v);
    s[static_cast<size_t>(a)] = 0.5 * std::sqrt(nearest);
  }
  return s;
}

// The centres sorted by norm, for Drake and Hamerly's annulus ("Accelerated k-means with
// adaptive distance bounds", 2012): a centre within distance r of x has a norm within r of
// |x|, so a scan that must find the two nearest centres, both known to be within r, compares x
// with that run of centres only. The run's distances are the kernel's, the same bits as a
// full scan, and ties go to the lower centre index as in ArgMin: the result is the full scan's.
class NormOrder {
 public:
  struct Nearest {
    int best = -1, second = -1;  // centre indices (second -1: there is no other centre)
    double best_d2 = kInf, second_d2 = kInf;
  };

  void Build(const RowMatrix& centers) {
    k_ = static_cast<int>(centers.rows());
    dim_ = static_cast<int>(centers.cols());
    std::vector<double> norm(static_cast<size_t>(k_));
    for (int j = 0; j < k_; ++j) norm[static_cast<size_t>(j)] = centers.row(j).norm();
    order_.resize(static_cast<size_t>(k_));
    std::iota(order_.begin(), order_.end(), 0);
    std::sort(order_.begin(), order_.end(), [&](int a, int b) {
      return norm[static_cast<size_t>(a)] != norm[static_cast<size_t>(b)]
                 ? norm[static_cast<size_t>(a)] < norm[static_cast<size_t>(b)]
                 : a < b;
    });
    sorted_norm_.resize(static_cast<size_t>(k_));
    table_.resize(static_cast<size_t>(k_) * static_cast<size_t>(dim_));
    for (int p = 0; p < k_; ++p) {
      const int j = order_[static_cast<size_t>(p)];
      sorted_norm_[static_cast<size_t>(p)] = norm[static_cast<size_t>(j)];
      for (int c = 0; c < dim_; ++c) table_[static_cast<size_t>(c * k_ + p)] = centers(j, c);
    }
    distances_.resize(static_cast<size_t>(k_));
  }

  // The two nearest centres of x (norm x_norm) among those whose norm is within r of it
  // (r = infinity: all), widened far beyond rounding.
  Nearest Scan(const double* x, double x_norm, double r) {
    int lo = 0, hi = k_;
    if (std::isfinite(r)) {
      const double reach = r + 1e-9 * (r + x_norm);
      lo = static_cast<int>(
          std::lower_bound(sorted_norm_.begin(), sorted_norm_.end(), x_norm - reach) -
          sorted_norm_.begin());
      hi = static_cast<int>(
          std::upper_bound(sorted_norm_.begin(), sorted_norm_.end(), x_norm + reach) -
          sorted_norm_.begin());
    }
    DistancesToRun(x, table_.data() + lo, hi - lo, k_, dim_, distances_.data());
    Nearest n;
    for (int p = lo; p < hi; ++p) {
      const double v = distances_[static_cast<size_t>(p - lo)];
      const int j = order_[static_cast<size_t>(p)];
      if (n.best < 0 || v < n.best_d2 || (v == n.best_d2 && j < n.best)) {
        n.second_d2 = n.best_d2;
        n.second = n.best;
        n.best_d2 = v;
        n.best = j;
      } else if (v < n.second_d2 || n.second < 0) {
        n.second_d2 = v;
        n.second = j;
      }
    }
    // Never empty when r holds the two nearest (it holds the point's own centre); should
    // rounding ever prove that wrong, the whole table decides.
    if (n.best < 0 && std::isfinite(r)) return Scan(x, x_norm, kInf);
    return n;
  }

 private:
  int k_ = 0, dim_ = 0;
  std::vector<int> order_;           // centre index at each sorted position
  std::vector<double> sorted_norm_;  // their norms, increasing
  std::vector<double> table_;        // their coordinates column by column (c * k + position)
  std::vector<double> distances_;
};

}  // namespace

Eigen::MatrixXd KMeansPlusPlus(const Eigen::Ref<const Eigen::MatrixXd>& points, int k,
                               uint64_t seed) {
  const Eigen::MatrixXd x = points;  // column-major, contiguous
  const Eigen::Index n = x.rows();
  const int dim = static_cast<int>(x.cols());
  if (k < 1 || n < k) Fail("k-means++: cannot choose {} centres among {} points", k, n);
  Rng rng(seed);
  Eigen::MatrixXd centers(k, dim);
  std::vector<double> d2(static_cast<size_t>(n), kInf);
  Eigen::RowVectorXd c = x.row(rng.UniformInt(0, n - 1));
  for (int j = 0;; ++j) {
    centers.row(j) = c;
    if (j + 1 == k) break;
    UpdateNearest(x.data(), n, dim, c.data(), d2.data());
    double total = 0.0;
    for (double v : d2) total += v;
    if (!(total > 0.0)) Fail("k-means++: fewer distinct points than the {} centres", k);
    const double target = rng.Uniform() * total;
    Eigen::Index pick = -1;
    double cumulative = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (d2[static_cast<size_t>(i)] <= 0.0) continue;
      pick = i;  // the last candidate catches a target lost to rounding
      cumulative += d2[static_cast<size_t>(i)];
      if (cumulative > target) break;
    }
    c = x.row(pick);
  }
  return centers;
}

LloydResult Lloyd(const Eigen::Ref<const Eigen::MatrixXd>& points, const Eigen::MatrixXd& initial,
                  int max_iterations, double epsilon) {
  const RowMatrix x = points;
  const Eigen::Index n = x.rows();
  const int k = static_cast<int>(initial.rows()), dim = static_cast<int>(x.cols());
  if (k < 1 || initial.cols() != dim) Fail("k-means: {} initial centres of dim {}", k, dim);
  RowMatrix centers = initial;
  std::vector<double> ct;
  std::vector<int> labels(static_cast<size_t>(n));
  std::vector<double> upper(static_cast<size_t>(n)), lower(static_cast<size_t>(n)),
      bound(static_cast<size_t>(n));
  std::vector<Eigen::Index> pending;                   // points whose bounds do not settle them
  std::vector<int> second_of(static_cast<size_t>(n));  // second nearest centre at the last scan
  std::vector<double> x_norm(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) x_norm[static_cast<size_t>(i)] = x.row(i).norm();
  NormOrder by_norm;
  // Comparison of point i with the centres within r of it (every centre for r = infinity),
  // which must hold its two nearest; returns its new label.
  auto scan = [&](Eigen::Index i, double r) {
    const size_t si = static_cast<size_t>(i);
    const NormOrder::Nearest near = by_norm.Scan(x.row(i).data(), x_norm[si], r);
    upper[si] = std::sqrt(near.best_d2);
    lower[si] = std::sqrt(near.second_d2);
    second_of[si] = near.second;
    return near.best;
  };
  Transpose(centers, &ct);
  by_norm.Build(centers);
  for (Eigen::Index i = 0; i < n; ++i) labels[static_cast<size_t>(i)] = scan(i, kInf);
  LloydResult result;
  for (int it = 1; it <= max_iterations; ++it) {
    const RowMatrix next = Means(x, labels, centers);
    std::vector<double> move(static_cast<size_t>(k));
    int far = 0;  // the centre that moved most; second_move: the largest move of the others
    double second_move = 0.0;
    for (int j = 0; j < k; ++j) {
      move[static_cast<size_t>(j)] =
          std::sqrt(SquaredDistance(centers.row(j).data(), next.row(j).data(), dim));
      if (move[static_cast<size_t>(j)] > move[static_cast<size_t>(far)]) far = j;
    }
    for (int j = 0; j < k; ++j) {
      if (j != far) second_move = std::max(second_move, move[static_cast<size_t>(j)]);
    }
    const double max_move = move[static_cast<size_t>(far)];
    result.iterations = it;
    if (max_move == 0.0) {
      result.converged = true;
      break;
    }
    centers = next;
    Transpose(centers, &ct);
    by_norm.Build(centers);
    const std::vector<double> half = HalfSeparations(centers, ct);
    // Three passes over the points, each point's steps in the same order as one loop (every
    // point's bounds and label are its own): the bounds alone; the exact distance to the own
    // centre of the points they do not settle (a loop without branches, whose independent
    // sums overlap); the annulus scan of the points still unsettled. The first pass has no
    // branch per point either (which points stay pending is not predictable): it writes every
    // index and advances the count past the unsettled ones only.
    pending.resize(static_cast<size_t>(n));
    size_t unsettled = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const size_t si = static_cast<size_t>(i);
      const int a = labels[si];
      upper[si] += move[static_cast<size_t>(a)];
      lower[si] -= a == far ? second_move : max_move;
      bound[si] = std::max(half[static_cast<size_t>(a)], lower[si]);
      pending[unsettled] = i;
      unsettled += !ProvablyNearest(upper[si], bound[si]);
    }
    pending.resize(unsettled);
    for (const Eigen::Index i : pending) {
      upper[static_cast<size_t>(i)] = std::sqrt(SquaredDistance(
          x.row(i).data(), centers.row(labels[static_cast<size_t>(i)]).data(), dim));
    }
    int changed = 0;
    for (const Eigen::Index i : pending) {
      const size_t si = static_cast<size_t>(i);
      if (ProvablyNearest(upper[si], bound[si])) continue;
      // Its centre (at upper, exact now) and the second nearest of its last scan bound the
      // distance of its two nearest centres.
      const int s = second_of[si];
      const double r =
          s < 0 ? kInf
                : std::max(upper[si],
                           std::sqrt(SquaredDistance(x.row(i).data(), centers.row(s).data(), dim)));
      const int b = scan(i, r);
      if (b != labels[si]) {
        labels[si] = b;
        ++changed;
      }
    }
    if (changed == 0) {
      result.converged = true;
      break;
    }
    if (max_move <= epsilon) break;
  }
  result.centers = centers;
  result.labels = std::move(labels);
  return result;
}

}  // namespace pbdvr::signal
