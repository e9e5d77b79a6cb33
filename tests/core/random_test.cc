#include "pbdvr/core/random.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace pbdvr {
namespace {

TEST(Rng, SameSeedSameNumbers) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal());
    (void)c;
  }
  EXPECT_NE(Rng(42).NextU64(), Rng(43).NextU64());
  EXPECT_NE(Rng::Derive(1, 0).NextU64(), Rng::Derive(1, 1).NextU64());
}

// DeriveU64 computes the engine's first number from part of its state: it is the standard
// engine's, on the seed range's edges and on random seeds and streams.
TEST(Rng, DeriveU64IsTheFirstNumberOfTheDerivedEngine) {
  std::mt19937_64 pick(3);
  std::vector<std::pair<uint64_t, uint64_t>> cases = {
      {0, 0}, {1, 0}, {1, 1}, {~uint64_t{0}, 0}, {0, ~uint64_t{0}}, {42, 0x6b6d65616e73}};
  for (int i = 0; i < 20000; ++i) cases.emplace_back(pick(), pick() % 1000);
  for (const auto& [seed, stream] : cases) {
    ASSERT_EQ(Rng::DeriveU64(seed, stream), Rng::Derive(seed, stream).NextU64())
        << seed << " " << stream;
  }
}

TEST(Rng, DistributionsHaveTheirMoments) {
  Rng r(7);
  const int n = 200000;
  double sum = 0, sum2 = 0, usum = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.Normal(2.0, 3.0);
    sum += x;
    sum2 += x * x;
    usum += r.Uniform();
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 2.0, 0.03);
  EXPECT_NEAR(std::sqrt(var), 3.0, 0.03);
  EXPECT_NEAR(usum / n, 0.5, 0.005);
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 50000; ++i) ++counts[static_cast<size_t>(r.UniformInt(0, 4))];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

// The vector draws take z first, then y, then x, on every compiler: a twin generator drawing
// the scalars one statement at a time gives the same components.
TEST(Rng, VectorsDrawZThenYThenX) {
  Rng a(11), b(11);
  for (int i = 0; i < 5; ++i) {  // odd count: the polar method's spare moves between vectors
    const Eigen::Vector3d n = a.NormalVector3();
    const double nz = b.Normal();
    const double ny = b.Normal();
    const double nx = b.Normal();
    EXPECT_EQ(n, Eigen::Vector3d(nx, ny, nz));
    const Eigen::Vector3d s = a.NormalVector3(0.25);
    const double sz = b.Normal(0.0, 0.25);
    const double sy = b.Normal(0.0, 0.25);
    const double sx = b.Normal(0.0, 0.25);
    EXPECT_EQ(s, Eigen::Vector3d(sx, sy, sz));
    const Eigen::Vector3d u = a.UniformVector3(-2.0, 3.0);
    const double uz = b.Uniform(-2.0, 3.0);
    const double uy = b.Uniform(-2.0, 3.0);
    const double ux = b.Uniform(-2.0, 3.0);
    EXPECT_EQ(u, Eigen::Vector3d(ux, uy, uz));
    EXPECT_TRUE((u.array() >= -2.0).all() && (u.array() < 3.0).all());
  }
}

TEST(Rng, ShuffleIsAPermutation) {
  Rng r(3);
  std::vector<int> v(50);
  for (int i = 0; i < 50; ++i) v[static_cast<size_t>(i)] = i;
  r.Shuffle(v);
  std::vector<int> s = v;
  std::sort(s.begin(), s.end());
  for (int i = 0; i < 50; ++i) EXPECT_EQ(s[static_cast<size_t>(i)], i);
  EXPECT_FALSE(std::is_sorted(v.begin(), v.end()));
}

}  // namespace
}  // namespace pbdvr
