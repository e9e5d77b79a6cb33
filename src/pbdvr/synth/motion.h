#pragma once
// Generative model of human point-to-point hand motion (documented in datasets/README.md):
// a minimum-jerk time law along a smooth path through via points, with speed that varies
// between demonstrations, physiological tremor (band 8-12 Hz), and occasional involuntary
// "wiggles" (short damped oscillations transverse to the path).

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/core/random.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::synth {

struct MotionOptions {
  double mean_speed_m_s = 0.25;       // average speed along the path
  double speed_variation = 0.15;      // relative SD of the speed between demonstrations
  double via_jitter_m = 0.0;          // SD of a random offset of each inner via point
  double tremor_rms_m = 0.0004;       // physiological tremor, RMS per axis
  double tremor_frequency_hz = 10.0;  // centre of the tremor band
  double wiggle_rate_hz = 0.0;        // expected involuntary wiggles per second
  double wiggle_amplitude_m = 0.02;   // peak transverse amplitude of a wiggle
  double wiggle_frequency_hz = 3.0;   // oscillation frequency of a wiggle
  // The Poisson process conditioned on at least this many wiggles (a demonstration meant to
  // be wiggly then always is): redrawn from its own stream until it has them.
  int min_wiggles = 0;
  double dwell_s = 0.0;  // still time at start and end (hand at rest)

  std::string Check() const;  // empty when valid
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct MotionSample {
  double t_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

// One demonstration from via.front() to via.back() through the inner via points (world frame),
// sampled at rate_hz. Orientation turns smoothly from `start` to `end` orientation.
std::vector<MotionSample> HumanMotion(
    const std::vector<Eigen::Vector3d>& via, double rate_hz, const MotionOptions& options, Rng& rng,
    const Eigen::Quaterniond& start = Eigen::Quaterniond::Identity(),
    const Eigen::Quaterniond& end = Eigen::Quaterniond::Identity());

// Same path, exactly `num_samples` samples equally spaced in time.
std::vector<MotionSample> HumanMotionSamples(const std::vector<Eigen::Vector3d>& via,
                                             int num_samples, const MotionOptions& options,
                                             Rng& rng);

// One drawn demonstration that can be evaluated at any time, for callers that sample the
// same motion at several rates (tracker and glove). HumanMotion and HumanMotionSamples are
// built on it and draw the same demonstration for the same generator state. The constructor
// takes exactly one number from `rng` (sub-streams are derived from it), so a caller's later
// draws do not depend on the options. Throws pbdvr::Error on fewer than two or non-finite via
// points, or invalid options.
class MotionPath {
 public:
  MotionPath(const std::vector<Eigen::Vector3d>& via, const MotionOptions& options, Rng& rng,
             const Eigen::Quaterniond& start = Eigen::Quaterniond::Identity(),
             const Eigen::Quaterniond& end = Eigen::Quaterniond::Identity());

  // Total time: dwell, movement, dwell (s).
  double duration_s() const { return 2.0 * dwell_s_ + move_s_; }
  // Time spent moving, without the dwells (s).
  double movement_duration_s() const { return move_s_; }
  // Length of the smooth path through the (jittered) via points (m).
  double path_length_m() const { return length_m_; }
  // The via points actually used (inner ones jittered).
  const std::vector<Eigen::Vector3d>& via() const { return via_; }
  // The pose at time t (clamped to [0, duration]); tremor continues during the dwells.
  MotionSample At(double t_s) const;
  // The pose without tremor and wiggles: the smooth minimum-jerk motion alone.
  MotionSample Nominal(double t_s) const;
  // Start times (s) of the involuntary wiggles of this demonstration.
  const std::vector<double>& wiggle_starts_s() const { return wiggle_t0_; }

 private:
  Eigen::Vector3d SegmentPoint(int segment, double u) const;
  Eigen::Vector3d PathPoint(double arc_m) const;
  Eigen::Vector3d PathTangent(double arc_m) const;
  double ArcAt(double t_s) const;  // arc length reached at time t by the minimum-jerk law

  MotionOptions options_;
  std::vector<Eigen::Vector3d> via_;
  // Centripetal Catmull-Rom segments: control points and knot spacing per segment.
  struct Segment {
    Eigen::Vector3d p0, p1, p2, p3;
    double t0, t1, t2, t3;
  };
  std::vector<Segment> segments_;
  // Arc-length table: arc_[i] is the length up to (segment seg_[i], parameter u_[i]).
  std::vector<double> arc_, u_;
  std::vector<int> seg_;
  double length_m_ = 0.0;
  double dwell_s_ = 0.0, move_s_ = 0.0;
  Eigen::Quaterniond start_, end_;
  // Tremor: per axis a few sinusoids in the tremor band.
  struct Sinusoid {
    int axis;
    double amplitude_m, frequency_hz, phase_rad;
  };
  std::vector<Sinusoid> tremor_;
  std::vector<double> wiggle_t0_;
  std::vector<Eigen::Vector3d> wiggle_dir_;
};

}  // namespace pbdvr::synth
