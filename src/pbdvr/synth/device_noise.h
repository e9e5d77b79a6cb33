#pragma once
// Device models (documented in datasets/README.md): what the FASTRAK and CyberGlove add to a
// true motion. Numbers from thesis table 2.2 and PROTOCOLS.md.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/core/random.h"
#include "pbdvr/session/session.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::synth {

struct FastrakModel {
  double position_noise_rms_m = 0.0008;  // 0.08 cm RMS static accuracy
  double angle_noise_rms_rad = 0.15 * 3.141592653589793 / 180.0;
  double position_resolution_m = 0.0004;  // 0.04 cm
  double angle_resolution_rad = 0.025 * 3.141592653589793 / 180.0;
  double rate_hz = 120.0;  // shared between active stations
  double latency_s = 0.004;
  double drop_probability = 0.0;  // records lost

  std::string Check() const;  // empty when valid
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct CyberGloveModel {
  int sensors = 22;  // 18 or 22
  double resolution_rad = 0.5 * 3.141592653589793 / 180.0;
  double repeatability_rad = 1.0 * 3.141592653589793 / 180.0;
  double rate_hz = 150.0;
  double drop_probability = 0.0;

  std::string Check() const;  // empty when valid
  void Describe(OptionRegistry& registry, std::string_view section);
};

// A true receiver pose (transmitter frame) as the FASTRAK reports it: noise then quantisation.
// `t_ns` is when the pose was true; the record is stamped t_ns + latency (when it arrives).
// Position noise is Gaussian per axis, orientation noise a Gaussian rotation vector per axis;
// the position is quantised per axis and the azimuth/elevation/roll angles
// (R = Rz(az) Ry(el) Rx(roll)) to the resolutions.
session::TrackerSample MeasureTracker(const Eigen::Isometry3d& transmitter_from_receiver,
                                      int64_t t_ns, int station, const FastrakModel& model,
                                      Rng& rng);

// A per-sensor offset/gain calibration of a synthetic glove (raw byte = angle / gain + offset).
std::vector<session::Calibration> DefaultGloveCalibration(int64_t device_id, int sensors);
// The same with |gain| = resolution_rad (the default uses the CyberGlove's 0.5 degrees).
// Flexion sensors: gain +resolution, offset about 41 (0.5 deg: -20..+107 deg); abduction
// sensors: gain -resolution (the sign a right-hand glove shows), offset about 128; wrist
// sensors: gain +resolution, offset about 128.
std::vector<session::Calibration> DefaultGloveCalibration(int64_t device_id, int sensors,
                                                          double resolution_rad);

// True joint angles (rad) as the glove reports them: repeatability noise, quantisation of the
// raw byte through the calibration, decoded angles in GloveSample::angles_rad.
session::GloveSample MeasureGlove(const std::vector<double>& true_angles_rad, int64_t t_ns,
                                  int64_t device_id, const std::vector<session::Calibration>& calib,
                                  const CyberGloveModel& model, Rng& rng);

// Record times (ns since session start, before latency) of one FASTRAK station over
// [0, duration_s]: the update rate is shared round-robin between `num_stations` active
// stations, so each station gets rate_hz / num_stations and station s (1-based) is offset by
// (s - 1) / rate_hz.
std::vector<int64_t> FastrakRecordTimes(double duration_s, int station, int num_stations,
                                        const FastrakModel& model);
// Record times of the glove over [0, duration_s] at model.rate_hz.
std::vector<int64_t> GloveRecordTimes(double duration_s, const CyberGloveModel& model);

// Record time stamps are int64 ns: n / rate_hz rounded, so long runs do not drift.
int64_t RecordTimeNs(int64_t n, double rate_hz);

}  // namespace pbdvr::synth
