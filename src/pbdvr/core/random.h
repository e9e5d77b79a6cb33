#pragma once
// Deterministic randomness: the only source of random numbers in pbdvr. The engine
// (mt19937_64) is fully specified by the standard and the distributions are written here, so
// the same seed gives the same numbers with any standard library.

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace pbdvr {

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}

  uint64_t NextU64() { return engine_(); }
  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [lo, hi] (inclusive), unbiased.
  int64_t UniformInt(int64_t lo, int64_t hi);
  // Standard normal (Marsaglia polar method).
  double Normal();
  double Normal(double mean, double sd) { return mean + sd * Normal(); }
  bool Bernoulli(double p) { return Uniform() < p; }
  // Random 3-vectors, their components drawn z first, then y, then x. The arguments of
  // Vector3d(Normal(), Normal(), Normal()) are unsequenced (GCC evaluated them right to left,
  // clang left to right, and the data differed by compiler); this is GCC's order, kept so that
  // its outputs stay the same, now on every compiler.
  Eigen::Vector3d NormalVector3();                       // standard normal components
  Eigen::Vector3d NormalVector3(double sd);              // each Normal(0, sd)
  Eigen::Vector3d UniformVector3(double lo, double hi);  // each Uniform(lo, hi)

  template <class T>
  void Shuffle(std::vector<T>& v) {
    for (size_t i = v.size(); i > 1; --i) {
      std::swap(v[i - 1], v[static_cast<size_t>(UniformInt(0, static_cast<int64_t>(i) - 1))]);
    }
  }

  // An independent stream derived from this generator's seed and `stream` (SplitMix64 mix),
  // so that sub-generators do not shift when another part draws more numbers.
  static Rng Derive(uint64_t seed, uint64_t stream);
  // Derive(seed, stream).NextU64(), the seed of a sub-stage, in an eighth of the work (the
  // engine's first number needs 157 of its 312 state words, and no twist of the others).
  static uint64_t DeriveU64(uint64_t seed, uint64_t stream);

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace pbdvr
