#pragma once
// Equalization (thesis section 4.3.1): the clustering distance (eq. 4.1) compares sample n of
// one demonstration with sample n of another, so every demonstration is brought to the length
// N of the shortest one first.
//   random     the thesis's method: keep a random subset of N samples of each longer demo,
//              order preserved and both endpoints kept (seeded; demo i uses Rng::Derive(seed, i)
//              so one demo's draw does not depend on the others).
//   arclength  N samples spaced uniformly along the polyline's arc length (linear
//              interpolation); deterministic, and robust to uneven speed.
//   none       the inputs must already have equal lengths (else pbdvr::Error).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/core/options.h"

namespace pbdvr::signal {

enum class EqualizeMethod { kRandom, kArcLength, kNone };
inline constexpr EnumName<EqualizeMethod> kEqualizeMethodNames[] = {
    {EqualizeMethod::kRandom, "random"},
    {EqualizeMethod::kArcLength, "arclength"},
    {EqualizeMethod::kNone, "none"}};
// The method's option name ("random", "arclength", "none"); empty for a value outside the enum.
inline std::string_view ToString(EqualizeMethod m) { return NameOf(m, kEqualizeMethodNames); }

struct EqualizeOptions {
  EqualizeMethod method = EqualizeMethod::kRandom;
  int target_length = 0;     // N; 0 = the length of the shortest demo
  uint64_t random_seed = 1;  // for method "random"

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

enum class EqualizeStatus { kOk, kUnchanged };
// The status as a name in lower snake case (e.g. "unchanged"); empty for a value outside the enum.
std::string_view ToString(EqualizeStatus status);

struct EqualizeResult {
  std::vector<Eigen::MatrixXd> demos;  // each N x columns
  // For "random" and "none": the indices of the original samples kept (increasing, first 0,
  // last n-1). Empty for "arclength" (its samples are interpolated).
  std::vector<std::vector<int>> kept_indices;
  int length = 0;                               // N
  EqualizeStatus status = EqualizeStatus::kOk;  // kUnchanged: all demos already had length N
  std::string message;
  std::string summary;
};

// Throws pbdvr::Error when there is no demo, a demo has fewer than 2 samples (or fewer than
// target_length), demos have different column counts, values are not finite, or method "none"
// is given demos of different lengths. Messages name the demo by its 0-based index.
EqualizeResult Equalize(const EqualizeOptions& options, const std::vector<Eigen::MatrixXd>& demos);

// The building blocks, for one demo (n rows): n >= length >= 2.
std::vector<int> RandomUndersampleIndices(int n, int length, uint64_t seed);
Eigen::MatrixXd ResampleArcLength(const Eigen::Ref<const Eigen::MatrixXd>& points, int length);

}  // namespace pbdvr::signal
