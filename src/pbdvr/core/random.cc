#include "pbdvr/core/random.h"

#include <cmath>

namespace pbdvr {

int64_t Rng::UniformInt(int64_t lo, int64_t hi) {
  const uint64_t range = static_cast<uint64_t>(hi - lo) + 1;
  if (range == 0) return static_cast<int64_t>(engine_());  // full 64-bit range
  const uint64_t limit = UINT64_MAX - UINT64_MAX % range;
  uint64_t x;
  do {
    x = engine_();
  } while (x >= limit);
  return lo + static_cast<int64_t>(x % range);
}

double Rng::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * Uniform() - 1.0;
    v = 2.0 * Uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double m = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * m;
  has_spare_ = true;
  return u * m;
}

Eigen::Vector3d Rng::NormalVector3() {
  const double z = Normal();
  const double y = Normal();
  const double x = Normal();
  return {x, y, z};
}

Eigen::Vector3d Rng::NormalVector3(double sd) {
  const double z = Normal(0.0, sd);
  const double y = Normal(0.0, sd);
  const double x = Normal(0.0, sd);
  return {x, y, z};
}

Eigen::Vector3d Rng::UniformVector3(double lo, double hi) {
  const double z = Uniform(lo, hi);
  const double y = Uniform(lo, hi);
  const double x = Uniform(lo, hi);
  return {x, y, z};
}

namespace {

// The seed of stream `stream` of `seed` (SplitMix64's mix).
uint64_t StreamSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The first number std::mt19937_64(seed) gives, from the state words it depends on: words 0, 1
// and 156 of the standard's seeding recurrence, one step of its twist and its tempering. The
// engine computes all 312 words twice (seeding, then the twist) for it.
uint64_t FirstOfMt19937_64(uint64_t seed) {
  uint64_t word = seed, word1 = 0;
  for (uint64_t i = 1; i <= 156; ++i) {
    word = 6364136223846793005ull * (word ^ (word >> 62)) + i;
    if (i == 1) word1 = word;
  }
  constexpr uint64_t kUpper = ~uint64_t{0} << 31;
  const uint64_t y = (seed & kUpper) | (word1 & ~kUpper);
  uint64_t z = word ^ (y >> 1) ^ ((y & 1) ? 0xB5026F5AA96619E9ull : 0);
  z ^= (z >> 29) & 0x5555555555555555ull;
  z ^= (z << 17) & 0x71D67FFFEDA60000ull;
  z ^= (z << 37) & 0xFFF7EEE000000000ull;
  return z ^ (z >> 43);
}

}  // namespace

Rng Rng::Derive(uint64_t seed, uint64_t stream) { return Rng(StreamSeed(seed, stream)); }

uint64_t Rng::DeriveU64(uint64_t seed, uint64_t stream) {
  return FirstOfMt19937_64(StreamSeed(seed, stream));
}

}  // namespace pbdvr
