#pragma once
// Device models (documented in datasets/README.md): what the FASTRAK and CyberGlove add to a
// true motion. Numbers from thesis table 2.2 and PROTOCOLS.md.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/core/random.h"
#include "pbdvr/session/session.h"

namespace pbdvr::synth {

struct FastrakModel {
  double position_noise_rms_m = 0.0008;      // 0.08 cm RMS static accuracy
  double angle_noise_rms_rad = 0.15 * 3.141592653589793 / 180.0;
  double position_resolution_m = 0.0004;     // 0.04 cm
  double angle_resolution_rad = 0.025 * 3.141592653589793 / 180.0;
  double rate_hz = 120.0;                    // shared between active stations
  double latency_s = 0.004;
  double drop_probability = 0.0;             // records lost
};

struct CyberGloveModel {
  int sensors = 22;                          // 18 or 22
  double resolution_rad = 0.5 * 3.141592653589793 / 180.0;
  double repeatability_rad = 1.0 * 3.141592653589793 / 180.0;
  double rate_hz = 150.0;
  double drop_probability = 0.0;
};

// A true receiver pose (transmitter frame) as the FASTRAK reports it: noise then quantisation.
session::TrackerSample MeasureTracker(const Eigen::Isometry3d& transmitter_from_receiver,
                                      int64_t t_ns, int station, const FastrakModel& model,
                                      Rng& rng);

// A per-sensor offset/gain calibration of a synthetic glove (raw byte = angle / gain + offset).
std::vector<session::Calibration> DefaultGloveCalibration(int64_t device_id, int sensors);

// True joint angles (rad) as the glove reports them: repeatability noise, quantisation of the
// raw byte through the calibration, decoded angles in GloveSample::angles_rad.
session::GloveSample MeasureGlove(const std::vector<double>& true_angles_rad, int64_t t_ns,
                                  int64_t device_id, const std::vector<session::Calibration>& calib,
                                  const CyberGloveModel& model, Rng& rng);

}  // namespace pbdvr::synth
