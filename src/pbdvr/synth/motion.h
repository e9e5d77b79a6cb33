#pragma once
// Generative model of human point-to-point hand motion (documented in datasets/README.md):
// a minimum-jerk time law along a smooth path through via points, with speed that varies
// between demonstrations, physiological tremor (band 8-12 Hz), and occasional involuntary
// "wiggles" (short damped oscillations transverse to the path).

#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/core/random.h"

namespace pbdvr::synth {

struct MotionOptions {
  double mean_speed_m_s = 0.25;      // average speed along the path
  double speed_variation = 0.15;     // relative SD of the speed between demonstrations
  double via_jitter_m = 0.0;         // SD of a random offset of each inner via point
  double tremor_rms_m = 0.0004;      // physiological tremor, RMS per axis
  double tremor_frequency_hz = 10.0; // centre of the tremor band
  double wiggle_rate_hz = 0.0;       // expected involuntary wiggles per second
  double wiggle_amplitude_m = 0.02;  // peak transverse amplitude of a wiggle
  double wiggle_frequency_hz = 3.0;  // oscillation frequency of a wiggle
  double dwell_s = 0.0;              // still time at start and end (hand at rest)
};

struct MotionSample {
  double t_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

// One demonstration from via.front() to via.back() through the inner via points (world frame),
// sampled at rate_hz. Orientation turns smoothly from `start` to `end` orientation.
std::vector<MotionSample> HumanMotion(const std::vector<Eigen::Vector3d>& via, double rate_hz,
                                      const MotionOptions& options, Rng& rng,
                                      const Eigen::Quaterniond& start = Eigen::Quaterniond::Identity(),
                                      const Eigen::Quaterniond& end = Eigen::Quaterniond::Identity());

// Same path, exactly `num_samples` samples equally spaced in time.
std::vector<MotionSample> HumanMotionSamples(const std::vector<Eigen::Vector3d>& via,
                                             int num_samples, const MotionOptions& options,
                                             Rng& rng);

}  // namespace pbdvr::synth
