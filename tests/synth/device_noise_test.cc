// Device models against their stated numbers (thesis tables 2.1 and 2.2): RMS noise,
// quantisation steps, repeatability, rates, latency and the raw byte range.

#include "pbdvr/synth/device_noise.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"

namespace pbdvr::synth {
namespace {

constexpr double kDeg = 3.141592653589793 / 180.0;

Eigen::Isometry3d SomePose() {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(0.31234, -0.12345, 0.20001));
  pose.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.5, 1.0).normalized()));
  return pose;
}

void AzElRoll(const Eigen::Quaterniond& q, double& az, double& el, double& roll) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  el = std::asin(-r(2, 0));
  az = std::atan2(r(1, 0), r(0, 0));
  roll = std::atan2(r(2, 1), r(2, 2));
}

bool OnGrid(double x, double step) { return std::abs(x / step - std::round(x / step)) < 1e-6; }

TEST(Fastrak, PositionNoiseRmsAndQuantisation) {
  const FastrakModel model;
  const Eigen::Isometry3d truth = SomePose();
  Rng rng(1);
  const int n = 40000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const auto s = MeasureTracker(truth, 0, 1, model, rng);
    const Eigen::Vector3d e = s.position_m - truth.translation();
    sum += e;
    sum2 += e.cwiseProduct(e);
    for (int a = 0; a < 3; ++a) ASSERT_TRUE(OnGrid(s.position_m[a], 0.0004)) << s.position_m[a];
    EXPECT_NEAR(s.orientation.norm(), 1.0, 1e-12);
  }
  // Gaussian noise then a uniform quantiser: variance sigma^2 + step^2 / 12 (Sheppard).
  const double expected = std::sqrt(0.0008 * 0.0008 + 0.0004 * 0.0004 / 12.0);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(std::sqrt(sum2[a] / n), expected, 0.02 * expected);
    EXPECT_NEAR(sum[a] / n, 0.0, 0.00003);
  }
}

TEST(Fastrak, AngleNoiseRmsAndQuantisation) {
  const FastrakModel model;
  const Eigen::Isometry3d truth = SomePose();
  const Eigen::Quaterniond q_true(truth.rotation());
  Rng rng(2);
  const int n = 40000;
  Eigen::Vector3d sum2 = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const auto s = MeasureTracker(truth, 0, 1, model, rng);
    const Eigen::AngleAxisd err(q_true.inverse() * s.orientation);
    const Eigen::Vector3d v = err.angle() * err.axis();
    sum2 += v.cwiseProduct(v);
    double az, el, roll;
    AzElRoll(s.orientation, az, el, roll);
    ASSERT_TRUE(OnGrid(az, 0.025 * kDeg) && OnGrid(el, 0.025 * kDeg) && OnGrid(roll, 0.025 * kDeg));
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(std::sqrt(sum2[a] / n), 0.15 * kDeg, 0.03 * 0.15 * kDeg);
  }
}

TEST(Fastrak, NoiselessModelOnlyQuantises) {
  FastrakModel model;
  model.position_noise_rms_m = 0.0;
  model.angle_noise_rms_rad = 0.0;
  Rng rng(3);
  const Eigen::Isometry3d truth = SomePose();
  const auto s = MeasureTracker(truth, 0, 2, model, rng);
  EXPECT_EQ(s.station, 2);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(std::abs(s.position_m[a] - truth.translation()[a]), 0.0002 + 1e-12);
  }
  // Three angles each off by at most half a step.
  EXPECT_LE(Eigen::Quaterniond(truth.rotation()).angularDistance(s.orientation),
            1.5 * 0.025 * kDeg);
}

TEST(Fastrak, LatencyShiftsTheStamp) {
  const FastrakModel model;
  Rng rng(4);
  EXPECT_EQ(MeasureTracker(SomePose(), 1'000'000'000, 1, model, rng).t_ns, 1'004'000'000);
}

TEST(Fastrak, RateIsSharedBetweenStations) {
  const FastrakModel model;
  const auto one = FastrakRecordTimes(10.0, 1, 1, model);
  EXPECT_EQ(one.size(), 1201u);
  EXPECT_NEAR((one.back() - one.front()) / 1e9 / (one.size() - 1), 1.0 / 120.0, 1e-12);
  std::set<int64_t> all;
  size_t total = 0;
  for (int s = 1; s <= 4; ++s) {
    const auto t = FastrakRecordTimes(10.0, s, 4, model);
    // 30 Hz per station when four are active.
    EXPECT_NEAR((t.back() - t.front()) / 1e9 / (t.size() - 1), 4.0 / 120.0, 1e-9);
    EXPECT_EQ(t.front(), RecordTimeNs(s - 1, 120.0));
    total += t.size();
    all.insert(t.begin(), t.end());
  }
  // Together the stations use every slot of the 120 Hz cycle exactly once.
  EXPECT_EQ(all.size(), total);
  EXPECT_EQ(total, one.size());
  FastrakModel slow;
  slow.rate_hz = 50.0;
  EXPECT_EQ(FastrakRecordTimes(2.0, 1, 1, slow).size(), 101u);
}

TEST(Fastrak, RejectsBadInput) {
  FastrakModel model;
  Rng rng(5);
  EXPECT_THROW(MeasureTracker(SomePose(), 0, 0, model, rng), Error);
  EXPECT_THROW(MeasureTracker(SomePose(), 0, 5, model, rng), Error);
  Eigen::Isometry3d bad = SomePose();
  bad.translation().x() = NAN;
  EXPECT_THROW(MeasureTracker(bad, 0, 1, model, rng), Error);
  EXPECT_THROW(FastrakRecordTimes(1.0, 3, 2, model), Error);
  model.rate_hz = 0.0;
  EXPECT_FALSE(model.Check().empty());
  EXPECT_THROW(FastrakRecordTimes(1.0, 1, 1, model), Error);
  EXPECT_TRUE(FastrakModel{}.Check().empty());
}

TEST(Fastrak, DeterministicForTheSeed) {
  const FastrakModel model;
  Rng a(9), b(9), c(10);
  const auto sa = MeasureTracker(SomePose(), 0, 1, model, a);
  const auto sb = MeasureTracker(SomePose(), 0, 1, model, b);
  const auto sc = MeasureTracker(SomePose(), 0, 1, model, c);
  EXPECT_EQ(sa.position_m, sb.position_m);
  EXPECT_EQ(sa.orientation.coeffs(), sb.orientation.coeffs());
  EXPECT_TRUE(sa.position_m != sc.position_m || sa.orientation.coeffs() != sc.orientation.coeffs());
}

TEST(CyberGlove, RepeatabilityAndQuantisation) {
  const CyberGloveModel model;
  const auto calib = DefaultGloveCalibration(7, 22);
  ASSERT_EQ(calib.size(), 22u);
  std::vector<double> truth(22, 30.0 * kDeg);
  truth[3] = 10.0 * kDeg;    // an abduction sensor (negative gain)
  truth[20] = -15.0 * kDeg;  // wrist pitch
  Rng rng(6);
  const int n = 20000;
  std::vector<double> sum(22, 0.0), sum2(22, 0.0);
  for (int i = 0; i < n; ++i) {
    const auto g = MeasureGlove(truth, 1000, 7, calib, model, rng);
    ASSERT_EQ(g.raw.size(), 22u);
    ASSERT_EQ(g.angles_rad.size(), 22u);
    EXPECT_EQ(g.device_id, 7);
    for (int s = 0; s < 22; ++s) {
      ASSERT_GE(g.raw[s], 1);
      // The decoded angle is the calibration applied to the raw byte.
      ASSERT_NEAR(g.angles_rad[s], (g.raw[s] - calib[s].offset) * calib[s].gain, 1e-15);
      const double e = g.angles_rad[s] - truth[s];
      sum[s] += e;
      sum2[s] += e * e;
    }
  }
  const double expected = std::sqrt(1.0 + 0.25 / 12.0) * kDeg;
  for (int s = 0; s < 22; ++s) {
    EXPECT_NEAR(std::sqrt(sum2[s] / n), expected, 0.03 * expected) << "sensor " << s;
    EXPECT_NEAR(sum[s] / n, 0.0, 0.05 * kDeg) << "sensor " << s;
    EXPECT_NEAR(std::abs(calib[s].gain), 0.5 * kDeg, 1e-15);
  }
}

TEST(CyberGlove, RawBytesAreNeverZero) {
  CyberGloveModel model;
  model.sensors = 18;
  const auto calib = DefaultGloveCalibration(1, 18);
  Rng rng(7);
  for (double angle : {-10.0, 10.0, -1000.0 * kDeg, 1000.0 * kDeg}) {
    const auto g = MeasureGlove(std::vector<double>(18, angle), 0, 1, calib, model, rng);
    for (uint8_t b : g.raw) {
      EXPECT_GE(b, 1);
      EXPECT_LE(b, 255);
    }
  }
}

TEST(CyberGlove, NoiselessReadingIsNearestStep) {
  CyberGloveModel model;
  model.repeatability_rad = 0.0;
  const auto calib = DefaultGloveCalibration(1, 22);
  Rng rng(8);
  std::vector<double> truth;
  for (int s = 0; s < 22; ++s) truth.push_back((5.0 + 2.37 * s) * kDeg * (s % 2 ? 1 : -0.3));
  const auto g = MeasureGlove(truth, 0, 1, calib, model, rng);
  for (int s = 0; s < 22; ++s) EXPECT_LE(std::abs(g.angles_rad[s] - truth[s]), 0.25 * kDeg + 1e-12);
}

TEST(CyberGlove, CalibrationKinds) {
  const auto c22 = DefaultGloveCalibration(3, 22);
  for (int s : {3, 10, 14, 18}) EXPECT_LT(c22[s].gain, 0.0);
  for (int s : {0, 1, 4, 5, 6, 19, 20, 21}) EXPECT_GT(c22[s].gain, 0.0);
  const auto c18 = DefaultGloveCalibration(3, 18, 0.4 * kDeg);
  for (int s : {3, 8, 11, 14}) EXPECT_LT(c18[s].gain, 0.0);
  for (const auto& c : c18) {
    EXPECT_EQ(c.device_id, 3);
    EXPECT_NEAR(std::abs(c.gain), 0.4 * kDeg, 1e-15);
  }
  EXPECT_THROW(DefaultGloveCalibration(3, 20), Error);
}

TEST(CyberGlove, RecordRate) {
  const CyberGloveModel model;
  const auto t = GloveRecordTimes(10.0, model);
  EXPECT_EQ(t.size(), 1501u);
  EXPECT_EQ(t.back(), 10'000'000'000);
  EXPECT_EQ(t[1], 6'666'667);
}

TEST(CyberGlove, RejectsBadInput) {
  const CyberGloveModel model;
  const auto calib = DefaultGloveCalibration(1, 22);
  Rng rng(9);
  EXPECT_THROW(MeasureGlove(std::vector<double>(18, 0.0), 0, 1, calib, model, rng), Error);
  std::vector<double> nan(22, 0.0);
  nan[5] = NAN;
  EXPECT_THROW(MeasureGlove(nan, 0, 1, calib, model, rng), Error);
  auto bad = calib;
  bad[2].gain = 0.0;
  EXPECT_THROW(MeasureGlove(std::vector<double>(22, 0.0), 0, 1, bad, model, rng), Error);
  CyberGloveModel m20;
  m20.sensors = 20;
  EXPECT_FALSE(m20.Check().empty());
  EXPECT_TRUE(CyberGloveModel{}.Check().empty());
}

}  // namespace
}  // namespace pbdvr::synth
