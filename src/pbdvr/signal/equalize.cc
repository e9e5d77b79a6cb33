#include "pbdvr/signal/equalize.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/core/random.h"

namespace pbdvr::signal {

std::string EqualizeOptions::Check() const {
  if (ToString(method).empty()) {
    return "equalize method must be random, arclength or none (got " +
           std::to_string(static_cast<int>(method)) + ")";
  }
  if (target_length < 0) return "target_length must be >= 0";
  if (target_length == 1) return "target_length must be 0 (shortest) or >= 2";
  return {};
}

void EqualizeOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.AddEnum(section, "method", &method, kEqualizeMethodNames,
                   "equalization to a common length N: random undersampling (thesis), "
                   "uniform arc-length resampling, or none");
  registry.Add(section, "target_length", &target_length,
               "common length N in samples (0 = the shortest demo)");
  registry.Add(section, "random_seed", &random_seed, "seed of the random undersampling");
}

std::vector<int> RandomUndersampleIndices(int n, int length, uint64_t seed) {
  if (length < 2 || n < length)
    Fail("random undersampling: cannot keep {} of {} samples", length, n);
  // A uniformly random (length-2)-subset of the interior 1..n-2 by a partial Fisher-Yates
  // shuffle: every subset is equally likely, and sorting restores time order.
  std::vector<int> interior(static_cast<size_t>(n - 2));
  for (int i = 0; i < n - 2; ++i) interior[static_cast<size_t>(i)] = i + 1;
  Rng rng(seed);
  const int pick = length - 2;
  for (int i = 0; i < pick; ++i) {
    const int j = static_cast<int>(rng.UniformInt(i, n - 3));
    std::swap(interior[static_cast<size_t>(i)], interior[static_cast<size_t>(j)]);
  }
  std::vector<int> kept(interior.begin(), interior.begin() + pick);
  std::sort(kept.begin(), kept.end());
  kept.insert(kept.begin(), 0);
  kept.push_back(n - 1);
  return kept;
}

Eigen::MatrixXd ResampleArcLength(const Eigen::Ref<const Eigen::MatrixXd>& points, int length) {
  const Eigen::Index n = points.rows();
  if (length < 2 || n < 2) Fail("arc-length resampling needs >= 2 samples in and out");
  std::vector<double> s(static_cast<size_t>(n), 0.0);
  for (Eigen::Index i = 1; i < n; ++i) {
    s[static_cast<size_t>(i)] =
        s[static_cast<size_t>(i - 1)] + (points.row(i) - points.row(i - 1)).norm();
  }
  const double total = s.back();
  Eigen::MatrixXd out(length, points.cols());
  out.row(0) = points.row(0);
  out.row(length - 1) = points.row(n - 1);
  if (total <= 0.0) {
    // A demo that never moves: every resampled point is that point.
    for (int k = 1; k + 1 < length; ++k) out.row(k) = points.row(0);
    return out;
  }
  Eigen::Index seg = 1;
  for (int k = 1; k + 1 < length; ++k) {
    const double target = total * k / (length - 1);
    while (seg < n - 1 && s[static_cast<size_t>(seg)] < target) ++seg;
    const double s0 = s[static_cast<size_t>(seg - 1)], s1 = s[static_cast<size_t>(seg)];
    const double u = s1 > s0 ? std::clamp((target - s0) / (s1 - s0), 0.0, 1.0) : 0.0;
    out.row(k) = (1.0 - u) * points.row(seg - 1) + u * points.row(seg);
  }
  return out;
}

EqualizeResult Equalize(const EqualizeOptions& options, const std::vector<Eigen::MatrixXd>& demos) {
  if (std::string why = options.Check(); !why.empty()) Fail("equalize: {}", why);
  if (demos.empty()) Fail("equalize: no demonstration given");
  const Eigen::Index cols = demos[0].cols();
  int shortest = static_cast<int>(demos[0].rows());
  bool all_equal = true;
  for (size_t i = 0; i < demos.size(); ++i) {
    const auto& d = demos[i];
    if (d.cols() != cols) {
      Fail("equalize: demo {} has {} columns, demo 0 has {}", i, d.cols(), cols);
    }
    if (d.rows() < 2)
      Fail("equalize: demo {} has {} sample(s), at least 2 are needed", i, d.rows());
    if (!d.allFinite()) Fail("equalize: demo {} holds a non-finite value", i);
    shortest = std::min(shortest, static_cast<int>(d.rows()));
    all_equal = all_equal && d.rows() == demos[0].rows();
  }
  EqualizeResult result;
  if (options.method == EqualizeMethod::kNone) {
    if (!all_equal) {
      for (size_t i = 0; i < demos.size(); ++i) {
        if (demos[i].rows() != demos[0].rows()) {
          Fail(
              "equalize: method 'none' needs demos of equal length, but demo 0 has {} samples "
              "and demo {} has {}",
              demos[0].rows(), i, demos[i].rows());
        }
      }
    }
    if (options.target_length > 0 && options.target_length != shortest) {
      Fail("equalize: method 'none' cannot change the length {} to target_length {}", shortest,
           options.target_length);
    }
  }
  const int length = options.target_length > 0 ? options.target_length : shortest;
  if (length > shortest) {
    Fail("equalize: target_length {} is longer than the shortest demo ({} samples)", length,
         shortest);
  }
  result.length = length;
  // One demo per item, each into its own slot: demo i draws from its own stream (seed, i), so
  // the result does not depend on the thread count.
  const bool arc = options.method == EqualizeMethod::kArcLength;
  bool changed = arc;  // arc length respaces every demo, the shortest too
  for (const auto& d : demos) changed = changed || d.rows() != length;
  result.demos.resize(demos.size());
  if (!arc) result.kept_indices.resize(demos.size());
  ParallelFor(demos.size(), [&](size_t i) {
    const auto& d = demos[i];
    const int n = static_cast<int>(d.rows());
    if (arc) {
      result.demos[i] = ResampleArcLength(d, length);
      return;
    }
    std::vector<int> kept;
    if (n == length) {
      kept.resize(static_cast<size_t>(n));
      for (int k = 0; k < n; ++k) kept[static_cast<size_t>(k)] = k;
    } else {
      kept = RandomUndersampleIndices(n, length, Rng::DeriveU64(options.random_seed, i));
    }
    Eigen::MatrixXd out(length, cols);
    for (int k = 0; k < length; ++k) out.row(k) = d.row(kept[static_cast<size_t>(k)]);
    result.demos[i] = std::move(out);
    result.kept_indices[i] = std::move(kept);
  });
  result.status = changed ? EqualizeStatus::kOk : EqualizeStatus::kUnchanged;
  result.message = changed ? "" : "all demos already had the common length";
  result.summary = fmt::format("equalized {} demos to N = {} samples ({})", demos.size(), length,
                               ToString(options.method));
  return result;
}

std::string_view ToString(EqualizeStatus status) {
  switch (status) {
    case EqualizeStatus::kOk:
      return "ok";
    case EqualizeStatus::kUnchanged:
      return "unchanged";
  }
  return {};
}

}  // namespace pbdvr::signal
