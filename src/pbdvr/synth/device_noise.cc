#include "pbdvr/synth/device_noise.h"

#include <algorithm>
#include <cmath>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::synth {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr int kMinRawByte = 1;  // 0 terminates a CyberGlove record: never a sensor value
constexpr int kMaxRawByte = 255;

bool Finite(double x) { return std::isfinite(x); }

double Quantise(double x, double step) { return step > 0.0 ? std::round(x / step) * step : x; }

Eigen::Quaterniond FromAzElRoll(double az, double el, double roll) {
  return (Eigen::AngleAxisd(az, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(el, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .normalized();
}

// R = Rz(az) Ry(el) Rx(roll), el in [-pi/2, pi/2] (the FASTRAK's Euler convention).
void ToAzElRoll(const Eigen::Matrix3d& r, double& az, double& el, double& roll) {
  el = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  az = std::atan2(r(1, 0), r(0, 0));
  roll = std::atan2(r(2, 1), r(2, 2));
}

Eigen::Quaterniond RotationVector(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-300) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

enum class SensorKind { kFlexion, kAbduction, kWrist };

SensorKind KindOf(int sensor, int sensors) {
  if (sensors == 22) {
    if (sensor == 3 || sensor == 10 || sensor == 14 || sensor == 18) return SensorKind::kAbduction;
    if (sensor == 20 || sensor == 21) return SensorKind::kWrist;
  } else {
    if (sensor == 3 || sensor == 8 || sensor == 11 || sensor == 14) return SensorKind::kAbduction;
    if (sensor == 16 || sensor == 17) return SensorKind::kWrist;
  }
  return SensorKind::kFlexion;
}

}  // namespace

std::string FastrakModel::Check() const {
  if (!Finite(position_noise_rms_m) || position_noise_rms_m < 0.0) {
    return "position_noise_rms_m must be >= 0";
  }
  if (!Finite(angle_noise_rms_rad) || angle_noise_rms_rad < 0.0) {
    return "angle_noise_rms_rad must be >= 0";
  }
  if (!Finite(position_resolution_m) || position_resolution_m < 0.0) {
    return "position_resolution_m must be >= 0";
  }
  if (!Finite(angle_resolution_rad) || angle_resolution_rad < 0.0) {
    return "angle_resolution_rad must be >= 0";
  }
  if (!Finite(rate_hz) || rate_hz <= 0.0) return "rate_hz must be > 0";
  if (!Finite(latency_s) || latency_s < 0.0) return "latency_s must be >= 0";
  if (!Finite(drop_probability) || drop_probability < 0.0 || drop_probability >= 1.0) {
    return "drop_probability must be in [0, 1)";
  }
  return {};
}

void FastrakModel::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "position_noise_rms_m", &position_noise_rms_m,
        "static position accuracy, RMS per axis (m)");
  r.Add(section, "angle_noise_rms_rad", &angle_noise_rms_rad,
        "static orientation accuracy, RMS per axis (rad)");
  r.Add(section, "position_resolution_m", &position_resolution_m, "position quantum (m)");
  r.Add(section, "angle_resolution_rad", &angle_resolution_rad,
        "azimuth/elevation/roll quantum (rad)");
  r.Add(section, "rate_hz", &rate_hz, "update rate shared between the active stations (Hz)");
  r.Add(section, "latency_s", &latency_s, "delay from measurement to record arrival (s)");
  r.Add(section, "drop_probability", &drop_probability, "probability that a record is lost");
}

std::string CyberGloveModel::Check() const {
  if (sensors != 18 && sensors != 22) return "sensors must be 18 or 22";
  if (!Finite(resolution_rad) || resolution_rad <= 0.0) return "resolution_rad must be > 0";
  if (!Finite(repeatability_rad) || repeatability_rad < 0.0) {
    return "repeatability_rad must be >= 0";
  }
  if (!Finite(rate_hz) || rate_hz <= 0.0) return "rate_hz must be > 0";
  if (!Finite(drop_probability) || drop_probability < 0.0 || drop_probability >= 1.0) {
    return "drop_probability must be in [0, 1)";
  }
  return {};
}

void CyberGloveModel::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "sensors", &sensors, "number of sensors (18 or 22)");
  r.Add(section, "resolution_rad", &resolution_rad, "angle per raw sensor unit (rad)");
  r.Add(section, "repeatability_rad", &repeatability_rad,
        "SD of a reading about the true angle (rad)");
  r.Add(section, "rate_hz", &rate_hz, "records per second (Hz)");
  r.Add(section, "drop_probability", &drop_probability, "probability that a record is lost");
}

session::TrackerSample MeasureTracker(const Eigen::Isometry3d& transmitter_from_receiver,
                                      int64_t t_ns, int station, const FastrakModel& model,
                                      Rng& rng) {
  if (const std::string problem = model.Check(); !problem.empty()) {
    Fail("FASTRAK model: {}", problem);
  }
  if (station < 1 || station > 4) Fail("FASTRAK station must be 1..4, got {}", station);
  if (!transmitter_from_receiver.matrix().allFinite()) {
    Fail("FASTRAK model: receiver pose at t = {} ns is not finite", t_ns);
  }
  session::TrackerSample out;
  out.station = station;
  out.t_ns = t_ns + static_cast<int64_t>(std::llround(model.latency_s * 1e9));

  // Always draw all six numbers so the stream does not depend on the noise levels.
  const Eigen::Vector3d dp = rng.NormalVector3();
  const Eigen::Vector3d dr = rng.NormalVector3();

  Eigen::Vector3d p = transmitter_from_receiver.translation() + model.position_noise_rms_m * dp;
  for (int i = 0; i < 3; ++i) p[i] = Quantise(p[i], model.position_resolution_m);
  out.position_m = p;

  const Eigen::Quaterniond q_true(transmitter_from_receiver.rotation());
  const Eigen::Quaterniond q_noisy = q_true * RotationVector(model.angle_noise_rms_rad * dr);
  double az, el, roll;
  ToAzElRoll(q_noisy.normalized().toRotationMatrix(), az, el, roll);
  Eigen::Quaterniond q = FromAzElRoll(Quantise(az, model.angle_resolution_rad),
                                      Quantise(el, model.angle_resolution_rad),
                                      Quantise(roll, model.angle_resolution_rad));
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one canonical sign
  out.orientation = q;
  return out;
}

std::vector<session::Calibration> DefaultGloveCalibration(int64_t device_id, int sensors) {
  return DefaultGloveCalibration(device_id, sensors, 0.5 * kPi / 180.0);
}

std::vector<session::Calibration> DefaultGloveCalibration(int64_t device_id, int sensors,
                                                          double resolution_rad) {
  if (sensors != 18 && sensors != 22) Fail("CyberGlove sensors must be 18 or 22, got {}", sensors);
  if (!Finite(resolution_rad) || resolution_rad <= 0.0) {
    Fail("CyberGlove resolution must be > 0");
  }
  std::vector<session::Calibration> out;
  for (int s = 0; s < sensors; ++s) {
    session::Calibration c;
    c.device_id = device_id;
    c.sensor = s;
    // A small fixed spread between sensors, as a real per-user calibration has.
    const double spread = static_cast<double>((s * 5) % 7 - 3);
    switch (KindOf(s, sensors)) {
      case SensorKind::kFlexion:
        c.offset = 41.0 + spread;
        c.gain = resolution_rad;
        break;
      case SensorKind::kAbduction:
        c.offset = 128.0 + spread;
        c.gain = -resolution_rad;
        break;
      case SensorKind::kWrist:
        c.offset = 128.0 + spread;
        c.gain = resolution_rad;
        break;
    }
    out.push_back(c);
  }
  return out;
}

session::GloveSample MeasureGlove(const std::vector<double>& true_angles_rad, int64_t t_ns,
                                  int64_t device_id, const std::vector<session::Calibration>& calib,
                                  const CyberGloveModel& model, Rng& rng) {
  if (const std::string problem = model.Check(); !problem.empty()) {
    Fail("CyberGlove model: {}", problem);
  }
  const size_t n = static_cast<size_t>(model.sensors);
  if (true_angles_rad.size() != n) {
    Fail("CyberGlove model: {} joint angles for a {}-sensor glove", true_angles_rad.size(), n);
  }
  if (calib.size() != n) {
    Fail("CyberGlove model: {} calibration rows for a {}-sensor glove", calib.size(), n);
  }
  session::GloveSample out;
  out.device_id = device_id;
  out.t_ns = t_ns;
  out.raw.resize(n);
  out.angles_rad.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const session::Calibration& c = calib[i];
    if (c.sensor != static_cast<int>(i)) {
      Fail("CyberGlove model: calibration row {} is for sensor {}", i, c.sensor);
    }
    if (!Finite(c.gain) || c.gain == 0.0 || !Finite(c.offset)) {
      Fail("CyberGlove model: calibration of sensor {} has a zero or non-finite gain/offset", i);
    }
    if (!Finite(true_angles_rad[i])) {
      Fail("CyberGlove model: angle of sensor {} at t = {} ns is not finite", i, t_ns);
    }
    const double reading = true_angles_rad[i] + model.repeatability_rad * rng.Normal();
    const double raw =
        std::clamp(std::round(reading / c.gain + c.offset), static_cast<double>(kMinRawByte),
                   static_cast<double>(kMaxRawByte));
    out.raw[i] = static_cast<uint8_t>(raw);
    out.angles_rad[i] = (raw - c.offset) * c.gain;
  }
  return out;
}

int64_t RecordTimeNs(int64_t n, double rate_hz) {
  return static_cast<int64_t>(std::llround(static_cast<double>(n) * 1e9 / rate_hz));
}

std::vector<int64_t> FastrakRecordTimes(double duration_s, int station, int num_stations,
                                        const FastrakModel& model) {
  if (const std::string problem = model.Check(); !problem.empty()) {
    Fail("FASTRAK model: {}", problem);
  }
  if (num_stations < 1 || num_stations > 4) {
    Fail("FASTRAK: active stations must be 1..4, got {}", num_stations);
  }
  if (station < 1 || station > num_stations) {
    Fail("FASTRAK: station {} is not one of the {} active stations", station, num_stations);
  }
  if (!Finite(duration_s) || duration_s < 0.0) Fail("FASTRAK: duration must be >= 0");
  std::vector<int64_t> out;
  const auto end_ns = static_cast<int64_t>(std::llround(duration_s * 1e9));
  // Cycle index n of the shared update clock; this station owns every num_stations-th slot.
  for (int64_t n = station - 1;; n += num_stations) {
    const int64_t t = RecordTimeNs(n, model.rate_hz);
    if (t > end_ns) break;
    out.push_back(t);
  }
  return out;
}

std::vector<int64_t> GloveRecordTimes(double duration_s, const CyberGloveModel& model) {
  if (const std::string problem = model.Check(); !problem.empty()) {
    Fail("CyberGlove model: {}", problem);
  }
  if (!Finite(duration_s) || duration_s < 0.0) Fail("CyberGlove: duration must be >= 0");
  std::vector<int64_t> out;
  const auto end_ns = static_cast<int64_t>(std::llround(duration_s * 1e9));
  for (int64_t n = 0;; ++n) {
    const int64_t t = RecordTimeNs(n, model.rate_hz);
    if (t > end_ns) break;
    out.push_back(t);
  }
  return out;
}

}  // namespace pbdvr::synth
