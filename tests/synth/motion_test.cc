// The human motion model against analytic references: the minimum-jerk speed law, the tremor
// RMS and band, the wiggle amplitude, and the via points the motion must reach.

#include "pbdvr/synth/motion.h"

#include <cmath>
#include <complex>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"

namespace pbdvr::synth {
namespace {

constexpr double kPi = 3.141592653589793;

MotionOptions Quiet() {
  MotionOptions o;
  o.speed_variation = 0.0;
  o.tremor_rms_m = 0.0;
  o.wiggle_rate_hz = 0.0;
  return o;
}

// Analytic minimum-jerk speed along a path of length L covered in time T.
double MinJerkSpeed(double tau, double length, double duration) {
  return length / duration * 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau);
}

TEST(Motion, StartsAndEndsAtViaEndpoints) {
  Rng rng(7);
  const std::vector<Eigen::Vector3d> via = {{0.1, 0.2, 0.0}, {0.3, 0.1, 0.2}, {0.5, -0.1, 0.05}};
  const auto m = HumanMotion(via, 120.0, Quiet(), rng);
  ASSERT_GE(m.size(), 3u);
  EXPECT_LT((m.front().position_m - via.front()).norm(), 1e-12);
  EXPECT_LT((m.back().position_m - via.back()).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(m.front().t_s, 0.0);
  for (size_t i = 1; i < m.size(); ++i) EXPECT_NEAR(m[i].t_s - m[i - 1].t_s, 1.0 / 120.0, 1e-12);
}

TEST(Motion, TremorBoundsTheEndpointError) {
  MotionOptions o;
  o.tremor_rms_m = 0.001;
  Rng rng(3);
  const std::vector<Eigen::Vector3d> via = {{0, 0, 0}, {0.4, 0, 0}};
  const auto m = HumanMotion(via, 100.0, o, rng);
  // Three equal sinusoids per axis of amplitude rms*sqrt(2/3): |sum| <= 3 * that.
  const double bound = 3.0 * o.tremor_rms_m * std::sqrt(2.0 / 3.0) + 1e-12;
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(std::abs(m.front().position_m[a] - via.front()[a]), bound);
    EXPECT_LE(std::abs(m.back().position_m[a] - via.back()[a]), bound);
  }
}

TEST(Motion, PassesThroughInnerViaPoint) {
  Rng rng(11);
  const std::vector<Eigen::Vector3d> via = {{0, 0, 0}, {0.2, 0.2, 0.1}, {0.4, 0, 0}};
  MotionPath path(via, Quiet(), rng);
  double best = 1e9;
  for (int k = 0; k <= 20000; ++k) {
    const auto s = path.Nominal(path.duration_s() * k / 20000.0);
    best = std::min(best, (s.position_m - via[1]).norm());
  }
  EXPECT_LT(best, 1e-4);
  EXPECT_GT(path.path_length_m(), (via[1] - via[0]).norm() + (via[2] - via[1]).norm() - 1e-9);
}

TEST(Motion, SpeedProfileIsMinimumJerkBell) {
  Rng rng(5);
  MotionOptions o = Quiet();
  o.mean_speed_m_s = 0.2;
  const std::vector<Eigen::Vector3d> via = {{0, 0, 0}, {0.15, 0.1, 0.05}, {0.3, 0.0, 0.2}};
  MotionPath path(via, o, rng);
  const double T = path.movement_duration_s();
  const double L = path.path_length_m();
  EXPECT_NEAR(L / T, o.mean_speed_m_s, 1e-9);
  const int n = 2000;
  const double h = T / n;
  std::vector<double> speed;
  double peak = 0.0;
  int argmax = 0;
  for (int k = 0; k < n; ++k) {
    const double t = (k + 0.5) * h;
    const double v =
        (path.Nominal(t + 0.5 * h).position_m - path.Nominal(t - 0.5 * h).position_m).norm() / h;
    speed.push_back(v);
    if (v > peak) peak = v, argmax = k;
    // Against the analytic law: within 1% of the peak speed 1.875 L/T.
    EXPECT_NEAR(v, MinJerkSpeed(t / T, L, T), 0.01 * 1.875 * L / T) << "t = " << t;
  }
  EXPECT_NEAR(peak, 1.875 * L / T, 0.01 * peak);
  EXPECT_NEAR((argmax + 0.5) / n, 0.5, 0.02);
  EXPECT_LT(speed.front(), 0.001 * peak);
  EXPECT_LT(speed.back(), 0.001 * peak);
  // Unimodal: rises to the peak, falls after (small tolerance for the arc-length table).
  for (int k = 1; k <= argmax; ++k) EXPECT_GE(speed[k], speed[k - 1] - 1e-4 * peak);
  for (int k = argmax + 1; k < n; ++k) EXPECT_LE(speed[k], speed[k - 1] + 1e-4 * peak);
}

TEST(Motion, SpeedVariesBetweenDemonstrations) {
  MotionOptions o = Quiet();
  o.speed_variation = 0.15;
  Rng rng(21);
  const std::vector<Eigen::Vector3d> via = {{0, 0, 0}, {0.3, 0, 0}};
  double sum = 0.0, sum2 = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    MotionPath p(via, o, rng);
    const double f = p.path_length_m() / p.movement_duration_s() / o.mean_speed_m_s;
    sum += f;
    sum2 += f * f;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.02);
  EXPECT_NEAR(sd, 0.15, 0.015);
}

TEST(Motion, TremorRmsAndBand) {
  MotionOptions o = Quiet();
  o.tremor_rms_m = 0.0004;
  o.dwell_s = 2.0;
  const std::vector<Eigen::Vector3d> via = {{0, 0, 0}, {0.1, 0, 0}};
  const double rate = 500.0;
  double ms = 0.0;
  int count = 0;
  double in_band = 0.0, total = 0.0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    MotionPath p(via, o, rng);
    std::vector<double> x;
    for (double t = 0.0; t < p.duration_s(); t += 1.0 / rate) {
      const Eigen::Vector3d d = p.At(t).position_m - p.Nominal(t).position_m;
      ms += d.squaredNorm() / 3.0;
      ++count;
      x.push_back(d.y());
    }
    // Power spectrum of one axis by a direct DFT, 0.25 Hz bins up to 40 Hz (a few seeds).
    if (seed > 5) continue;
    for (double f = 0.25; f <= 40.0; f += 0.25) {
      std::complex<double> acc = 0.0;
      for (size_t k = 0; k < x.size(); ++k) {
        acc += x[k] * std::polar(1.0, -2.0 * kPi * f * static_cast<double>(k) / rate);
      }
      const double power = std::norm(acc);
      total += power;
      if (f >= 7.0 && f <= 13.0) in_band += power;
    }
  }
  EXPECT_NEAR(std::sqrt(ms / count), o.tremor_rms_m, 0.1 * o.tremor_rms_m);
  EXPECT_GT(in_band / total, 0.9);
}

TEST(Motion, WigglesAreTransverseWithTheStatedPeak) {
  MotionOptions o = Quiet();
  o.wiggle_rate_hz = 0.5;
  o.wiggle_amplitude_m = 0.02;
  o.wiggle_frequency_hz = 3.0;
  o.mean_speed_m_s = 0.1;
  const std::vector<Eigen::Vector3d> via = {{0, 0, 0}, {0.5, 0.1, 0.0}};
  int wiggles = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    Rng rng(seed);
    MotionPath p(via, o, rng);
    const auto& starts = p.wiggle_starts_s();
    for (size_t i = 0; i < starts.size(); ++i) {
      const double len = 2.0 / o.wiggle_frequency_hz;
      const bool overlaps = (i > 0 && starts[i] - starts[i - 1] < len) ||
                            (i + 1 < starts.size() && starts[i + 1] - starts[i] < len);
      if (overlaps) continue;
      double peak = 0.0, along = 0.0;
      const Eigen::Vector3d dir = (via[1] - via[0]).normalized();
      for (int k = 0; k <= 400; ++k) {
        const double t = starts[i] + len * k / 400.0;
        const Eigen::Vector3d d = p.At(t).position_m - p.Nominal(t).position_m;
        peak = std::max(peak, d.norm());
        along = std::max(along, std::abs(d.dot(dir)));
      }
      EXPECT_NEAR(peak, o.wiggle_amplitude_m, 0.01 * o.wiggle_amplitude_m);
      EXPECT_LT(along, 1e-3 * o.wiggle_amplitude_m);  // straight path: tangent is fixed
      ++wiggles;
    }
    // Endpoints are untouched by wiggles.
    EXPECT_LT((p.At(0.0).position_m - via[0]).norm(), 1e-12);
    EXPECT_LT((p.At(p.duration_s()).position_m - via[1]).norm(), 1e-12);
  }
  EXPECT_GT(wiggles, 10);
}

TEST(Motion, WiggleCountFollowsTheRate) {
  MotionOptions o = Quiet();
  o.wiggle_rate_hz = 1.0;
  o.wiggle_frequency_hz = 4.0;
  const std::vector<Eigen::Vector3d> via = {{0, 0, 0}, {0.5, 0, 0}};
  Rng rng(99);
  double count = 0.0, expected = 0.0;
  for (int i = 0; i < 400; ++i) {
    MotionPath p(via, o, rng);
    count += static_cast<double>(p.wiggle_starts_s().size());
    expected += o.wiggle_rate_hz * (p.movement_duration_s() - 2.0 / o.wiggle_frequency_hz);
  }
  EXPECT_NEAR(count / expected, 1.0, 0.1);
}

TEST(Motion, MinWigglesConditionsThePoissonProcess) {
  // Reference: for a Poisson count N of mean lambda, E[N | N >= m] = (lambda - sum_{k<m} k
  // p_k) / (1 - sum_{k<m} p_k), with lambda = rate x the time a wiggle may start in.
  MotionOptions o = Quiet();
  o.wiggle_rate_hz = 1.5;
  o.wiggle_frequency_hz = 3.0;
  o.speed_variation = 0.15;
  const std::vector<Eigen::Vector3d> via = {{0, 0, 0}, {0.3, 0.1, 0.1}, {0.6, 0, 0}};
  double count = 0.0, expected = 0.0;
  int kept = 0;
  for (uint64_t seed = 1; seed <= 400; ++seed) {
    o.min_wiggles = 0;
    Rng r0(seed);
    const MotionPath plain(via, o, r0);
    o.min_wiggles = 3;
    Rng r3(seed);
    const MotionPath cond(via, o, r3);
    ASSERT_GE(cond.wiggle_starts_s().size(), 3u) << seed;
    // A first draw that already has enough wiggles is the demonstration drawn without the
    // condition (same wiggles, same motion otherwise).
    if (plain.wiggle_starts_s().size() >= 3) {
      EXPECT_EQ(cond.wiggle_starts_s(), plain.wiggle_starts_s()) << seed;
      ++kept;
    }
    EXPECT_EQ(cond.Nominal(0.5).position_m, plain.Nominal(0.5).position_m);
    const double lambda =
        o.wiggle_rate_hz * (cond.movement_duration_s() - 2.0 / o.wiggle_frequency_hz);
    double p = std::exp(-lambda), below = 0.0, below_mean = 0.0;
    for (int k = 0; k < 3; ++k) {
      below += p;
      below_mean += k * p;
      p *= lambda / (k + 1);
    }
    count += static_cast<double>(cond.wiggle_starts_s().size());
    expected += (lambda - below_mean) / (1.0 - below);
  }
  EXPECT_GT(kept, 50);
  EXPECT_NEAR(count / expected, 1.0, 0.05);
}

TEST(Motion, MinWigglesNeedsWigglesAndRoomForThem) {
  MotionOptions o = Quiet();
  o.min_wiggles = -1;
  EXPECT_FALSE(o.Check().empty());
  o.min_wiggles = 1;  // wiggle_rate_hz 0
  EXPECT_FALSE(o.Check().empty());
  o.wiggle_rate_hz = 1.0;
  EXPECT_TRUE(o.Check().empty());
  o.mean_speed_m_s = 10.0;  // a 0.05 s movement: no room for a 0.67 s wiggle
  Rng rng(3);
  EXPECT_THROW(MotionPath({{0, 0, 0}, {0.5, 0, 0}}, o, rng), Error);
}

TEST(Motion, NoWigglesWhenDisabled) {
  Rng rng(4);
  MotionPath p({{0, 0, 0}, {0.5, 0, 0}}, Quiet(), rng);
  EXPECT_TRUE(p.wiggle_starts_s().empty());
  for (int k = 0; k <= 100; ++k) {
    const double t = p.duration_s() * k / 100.0;
    EXPECT_EQ(p.At(t).position_m, p.Nominal(t).position_m);
  }
}

TEST(Motion, DeterministicForTheSeedAndTakesOneDraw) {
  const std::vector<Eigen::Vector3d> via = {{0, 0, 0}, {0.2, 0.1, 0}, {0.4, 0, 0.1}};
  MotionOptions o;
  o.wiggle_rate_hz = 1.0;
  o.via_jitter_m = 0.01;
  Rng a(42), b(42), c(43);
  const auto ma = HumanMotion(via, 120.0, o, a);
  const auto mb = HumanMotion(via, 120.0, o, b);
  const auto mc = HumanMotion(via, 120.0, o, c);
  ASSERT_EQ(ma.size(), mb.size());
  for (size_t i = 0; i < ma.size(); ++i) EXPECT_EQ(ma[i].position_m, mb[i].position_m);
  EXPECT_TRUE(ma.size() != mc.size() ||
              ma[ma.size() / 2].position_m != mc[mc.size() / 2].position_m);
  Rng d(42), e(42);
  MotionPath p(via, o, d);
  e.NextU64();
  EXPECT_EQ(d.NextU64(), e.NextU64());
}

TEST(Motion, OrientationTurnsFromStartToEnd) {
  Rng rng(8);
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond q1(Eigen::AngleAxisd(1.2, Eigen::Vector3d(1, 1, 0).normalized()));
  const auto m = HumanMotion({{0, 0, 0}, {0.3, 0, 0}}, 60.0, Quiet(), rng, q0, q1);
  EXPECT_LT(m.front().orientation.angularDistance(q0), 1e-9);
  EXPECT_LT(m.back().orientation.angularDistance(q1), 1e-9);
}

TEST(Motion, FixedSampleCount) {
  Rng rng(2);
  const std::vector<Eigen::Vector3d> via = {{0, 0, 0}, {0.3, 0.3, 0}};
  const auto m = HumanMotionSamples(via, 159, Quiet(), rng);
  ASSERT_EQ(m.size(), 159u);
  EXPECT_LT((m.front().position_m - via[0]).norm(), 1e-12);
  EXPECT_LT((m.back().position_m - via[1]).norm(), 1e-12);
  const double dt = m[1].t_s - m[0].t_s;
  for (size_t i = 1; i < m.size(); ++i) EXPECT_NEAR(m[i].t_s - m[i - 1].t_s, dt, 1e-12);
}

TEST(Motion, RejectsBadInput) {
  Rng rng(1);
  EXPECT_THROW(HumanMotion({{0, 0, 0}}, 120.0, Quiet(), rng), Error);
  EXPECT_THROW(HumanMotion({{0, 0, 0}, {NAN, 0, 0}}, 120.0, Quiet(), rng), Error);
  EXPECT_THROW(HumanMotion({{0, 0, 0}, {1, 0, 0}}, 0.0, Quiet(), rng), Error);
  MotionOptions bad = Quiet();
  bad.mean_speed_m_s = -1.0;
  EXPECT_FALSE(bad.Check().empty());
  EXPECT_THROW(HumanMotion({{0, 0, 0}, {1, 0, 0}}, 120.0, bad, rng), Error);
  EXPECT_THROW(HumanMotionSamples({{0, 0, 0}, {1, 0, 0}}, 0, Quiet(), rng), Error);
  EXPECT_TRUE(MotionOptions{}.Check().empty());
}

TEST(Motion, IdenticalViaPointsStayPut) {
  Rng rng(1);
  MotionOptions o = Quiet();
  o.dwell_s = 0.5;
  const auto m = HumanMotion({{0.1, 0.2, 0.3}, {0.1, 0.2, 0.3}}, 50.0, o, rng);
  ASSERT_GE(m.size(), 2u);
  for (const auto& s : m) EXPECT_LT((s.position_m - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), 1e-12);
}

}  // namespace
}  // namespace pbdvr::synth
