#include "pbdvr/synth/motion.h"

#include <algorithm>
#include <cmath>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::synth {
namespace {

constexpr double kPiRad = 3.141592653589793;
constexpr int kTableStepsPerSegment = 256;  // arc-length table resolution
constexpr int kTremorSinusoidsPerAxis = 3;
constexpr double kWiggleCycles = 2.0;  // a wiggle lasts two oscillation periods
// Points closer than this are merged: a zero-length segment has no tangent.
constexpr double kSamePointM = 1e-9;
// A pure re-orientation still takes time: 0.1 m of path per radian of turn.
constexpr double kPathPerTurnM = 0.1;

// Unnormalised wiggle shape over u in [0, kWiggleCycles] periods: a sine under a decaying,
// tapering envelope, zero at both ends so the path stays continuous.
double WiggleShape(double u) {
  if (u <= 0.0 || u >= kWiggleCycles) return 0.0;
  return std::sin(2.0 * kPiRad * u) * std::exp(-u) * (1.0 - u / kWiggleCycles);
}

// 1 / peak |WiggleShape|, so that wiggle_amplitude_m is the peak transverse displacement.
double WiggleNormaliser() {
  static const double norm = [] {
    double peak = 0.0;
    for (int i = 0; i <= 20000; ++i) {
      peak = std::max(peak, std::abs(WiggleShape(kWiggleCycles * i / 20000.0)));
    }
    return 1.0 / peak;
  }();
  return norm;
}

double MinimumJerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  const double t3 = tau * tau * tau;
  return t3 * (10.0 - 15.0 * tau + 6.0 * tau * tau);
}

bool IsFinite(double x) { return std::isfinite(x); }

}  // namespace

std::string MotionOptions::Check() const {
  if (!IsFinite(mean_speed_m_s) || mean_speed_m_s <= 0.0) return "mean_speed_m_s must be > 0";
  if (!IsFinite(speed_variation) || speed_variation < 0.0 || speed_variation >= 1.0) {
    return "speed_variation must be in [0, 1)";
  }
  if (!IsFinite(via_jitter_m) || via_jitter_m < 0.0) return "via_jitter_m must be >= 0";
  if (!IsFinite(tremor_rms_m) || tremor_rms_m < 0.0) return "tremor_rms_m must be >= 0";
  if (!IsFinite(tremor_frequency_hz) || tremor_frequency_hz <= 0.0) {
    return "tremor_frequency_hz must be > 0";
  }
  if (!IsFinite(wiggle_rate_hz) || wiggle_rate_hz < 0.0) return "wiggle_rate_hz must be >= 0";
  if (!IsFinite(wiggle_amplitude_m) || wiggle_amplitude_m < 0.0) {
    return "wiggle_amplitude_m must be >= 0";
  }
  if (!IsFinite(wiggle_frequency_hz) || wiggle_frequency_hz <= 0.0) {
    return "wiggle_frequency_hz must be > 0";
  }
  if (!IsFinite(dwell_s) || dwell_s < 0.0) return "dwell_s must be >= 0";
  if (min_wiggles < 0) return "min_wiggles must be >= 0";
  if (min_wiggles > 0 && (wiggle_rate_hz <= 0.0 || wiggle_amplitude_m <= 0.0)) {
    return "min_wiggles > 0 needs wiggle_rate_hz > 0 and wiggle_amplitude_m > 0";
  }
  return {};
}

void MotionOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "mean_speed_m_s", &mean_speed_m_s, "average hand speed along the path (m/s)");
  r.Add(section, "speed_variation", &speed_variation,
        "relative SD of the speed between demonstrations");
  r.Add(section, "via_jitter_m", &via_jitter_m,
        "SD of a random offset of each inner via point (m)");
  r.Add(section, "tremor_rms_m", &tremor_rms_m, "physiological tremor, RMS per axis (m)");
  r.Add(section, "tremor_frequency_hz", &tremor_frequency_hz,
        "centre of the tremor band (band is +-20%)");
  r.Add(section, "wiggle_rate_hz", &wiggle_rate_hz, "expected involuntary wiggles per second");
  r.Add(section, "wiggle_amplitude_m", &wiggle_amplitude_m,
        "peak transverse amplitude of a wiggle (m)");
  r.Add(section, "wiggle_frequency_hz", &wiggle_frequency_hz,
        "oscillation frequency of a wiggle (Hz)");
  r.Add(section, "min_wiggles", &min_wiggles,
        "at least this many wiggles (the Poisson process conditioned on it)");
  r.Add(section, "dwell_s", &dwell_s, "still time at start and end (s)");
}

MotionPath::MotionPath(const std::vector<Eigen::Vector3d>& via, const MotionOptions& options,
                       Rng& rng, const Eigen::Quaterniond& start, const Eigen::Quaterniond& end)
    : options_(options), via_(via), start_(start.normalized()), end_(end.normalized()) {
  if (const std::string problem = options.Check(); !problem.empty()) {
    Fail("motion options: {}", problem);
  }
  if (via.size() < 2) Fail("human motion needs at least 2 via points, got {}", via.size());
  for (size_t i = 0; i < via.size(); ++i) {
    if (!via[i].allFinite()) Fail("human motion: via point {} is not finite", i);
  }
  if (!start.coeffs().allFinite() || !end.coeffs().allFinite() || start.norm() < 1e-12 ||
      end.norm() < 1e-12) {
    Fail("human motion: start/end orientation is not a valid quaternion");
  }
  // One draw from the caller; independent sub-streams per random ingredient, so that turning
  // one ingredient off does not change the others.
  const uint64_t seed = rng.NextU64();
  Rng jitter_rng = Rng::Derive(seed, 1);
  Rng speed_rng = Rng::Derive(seed, 2);
  Rng tremor_rng = Rng::Derive(seed, 3);
  Rng wiggle_rng = Rng::Derive(seed, 4);

  for (size_t i = 1; i + 1 < via_.size(); ++i) {
    via_[i] += options.via_jitter_m * jitter_rng.NormalVector3();
  }

  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : via_) {
    if (pts.empty() || (p - pts.back()).norm() > kSamePointM) pts.push_back(p);
  }
  if (pts.size() >= 2) {
    const size_t m = pts.size();
    auto point = [&](long i) -> Eigen::Vector3d {
      if (i < 0) return 2.0 * pts[0] - pts[1];
      if (i >= static_cast<long>(m)) return 2.0 * pts[m - 1] - pts[m - 2];
      return pts[static_cast<size_t>(i)];
    };
    for (long i = 0; i + 1 < static_cast<long>(m); ++i) {
      Segment s;
      s.p0 = point(i - 1);
      s.p1 = point(i);
      s.p2 = point(i + 1);
      s.p3 = point(i + 2);
      // Centripetal parametrisation (alpha = 1/2): no cusps or self-intersections.
      s.t0 = 0.0;
      s.t1 = s.t0 + std::sqrt((s.p1 - s.p0).norm());
      s.t2 = s.t1 + std::sqrt((s.p2 - s.p1).norm());
      s.t3 = s.t2 + std::sqrt((s.p3 - s.p2).norm());
      segments_.push_back(s);
    }
  }
  // Arc-length table so that the time law is applied to distance travelled.
  auto eval = [this](int seg, double u) { return SegmentPoint(seg, u); };
  if (!segments_.empty()) {
    Eigen::Vector3d prev = eval(0, 0.0);
    arc_.push_back(0.0);
    seg_.push_back(0);
    u_.push_back(0.0);
    for (int s = 0; s < static_cast<int>(segments_.size()); ++s) {
      for (int k = 1; k <= kTableStepsPerSegment; ++k) {
        const double u = static_cast<double>(k) / kTableStepsPerSegment;
        const Eigen::Vector3d p = eval(s, u);
        arc_.push_back(arc_.back() + (p - prev).norm());
        seg_.push_back(s);
        u_.push_back(u);
        prev = p;
      }
    }
    length_m_ = arc_.back();
  }

  const double speed_factor = std::max(0.3, 1.0 + options.speed_variation * speed_rng.Normal());
  const double turn_rad = start_.angularDistance(end_);
  move_s_ = std::max(length_m_, kPathPerTurnM * turn_rad) / (options.mean_speed_m_s * speed_factor);
  dwell_s_ = options.dwell_s;

  // Tremor: a few sinusoids per axis with random frequencies in the band and random phases;
  // K equal sinusoids of amplitude a have RMS a * sqrt(K / 2).
  const double amplitude = options.tremor_rms_m * std::sqrt(2.0 / kTremorSinusoidsPerAxis);
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < kTremorSinusoidsPerAxis; ++k) {
      Sinusoid s;
      s.axis = axis;
      s.amplitude_m = amplitude;
      s.frequency_hz = options.tremor_frequency_hz * tremor_rng.Uniform(0.8, 1.2);
      s.phase_rad = tremor_rng.Uniform(0.0, 2.0 * kPiRad);
      tremor_.push_back(s);
    }
  }

  // Wiggles: a Poisson process during the movement; each lies wholly inside it so that the
  // demonstration still starts and ends at its via points. With min_wiggles, a draw with fewer
  // is thrown away and the process drawn again from the same stream (rejection sampling: the
  // process conditioned on N >= min_wiggles; a first draw that has enough is kept as it is).
  const double wiggle_len_s = kWiggleCycles / options.wiggle_frequency_hz;
  if (options.wiggle_rate_hz > 0.0 && options.wiggle_amplitude_m > 0.0 && move_s_ > wiggle_len_s &&
      length_m_ > 0.0) {
    const double last = dwell_s_ + move_s_ - wiggle_len_s;
    constexpr int kMaxDraws = 10000;
    for (int draw = 0;; ++draw) {
      if (draw == kMaxDraws) {
        Fail("human motion: no draw of {} tries had {} wiggles ({:.2f} expected in {:.2f} s)",
             kMaxDraws, options.min_wiggles, options.wiggle_rate_hz * (last - dwell_s_),
             last - dwell_s_);
      }
      wiggle_t0_.clear();
      wiggle_dir_.clear();
      double t = dwell_s_;
      while (true) {
        t += -std::log(1.0 - wiggle_rng.Uniform()) / options.wiggle_rate_hz;
        if (t > last) break;
        const Eigen::Vector3d tangent = PathTangent(ArcAt(t + 0.5 * wiggle_len_s));
        Eigen::Vector3d dir;
        do {
          dir = wiggle_rng.NormalVector3();
          dir -= dir.dot(tangent) * tangent;
        } while (dir.norm() < 1e-3);
        wiggle_t0_.push_back(t);
        wiggle_dir_.push_back(dir.normalized());
      }
      if (static_cast<int>(wiggle_t0_.size()) >= options.min_wiggles) break;
    }
  } else if (options.min_wiggles > 0) {
    Fail(
        "human motion: a movement of {:.3f} s has no room for a wiggle of {:.3f} s "
        "(min_wiggles {})",
        move_s_, wiggle_len_s, options.min_wiggles);
  }
}

Eigen::Vector3d MotionPath::SegmentPoint(int seg, double u) const {
  const Segment& s = segments_[static_cast<size_t>(seg)];
  const double t = s.t1 + u * (s.t2 - s.t1);
  // Barry-Goldman pyramid for a Catmull-Rom segment with non-uniform knots.
  const Eigen::Vector3d a1 = ((s.t1 - t) * s.p0 + (t - s.t0) * s.p1) / (s.t1 - s.t0);
  const Eigen::Vector3d a2 = ((s.t2 - t) * s.p1 + (t - s.t1) * s.p2) / (s.t2 - s.t1);
  const Eigen::Vector3d a3 = ((s.t3 - t) * s.p2 + (t - s.t2) * s.p3) / (s.t3 - s.t2);
  const Eigen::Vector3d b1 = ((s.t2 - t) * a1 + (t - s.t0) * a2) / (s.t2 - s.t0);
  const Eigen::Vector3d b2 = ((s.t3 - t) * a2 + (t - s.t1) * a3) / (s.t3 - s.t1);
  return ((s.t2 - t) * b1 + (t - s.t1) * b2) / (s.t2 - s.t1);
}

Eigen::Vector3d MotionPath::PathPoint(double arc_m) const {
  if (segments_.empty()) return via_.front();
  if (arc_m <= 0.0) return SegmentPoint(0, 0.0);
  if (arc_m >= length_m_) return SegmentPoint(static_cast<int>(segments_.size()) - 1, 1.0);
  const size_t j =
      static_cast<size_t>(std::upper_bound(arc_.begin(), arc_.end(), arc_m) - arc_.begin()) - 1;
  const int seg = seg_[j + 1];
  const double u0 = seg_[j] == seg ? u_[j] : 0.0;
  const double u1 = u_[j + 1];
  const double span = arc_[j + 1] - arc_[j];
  const double w = span > 0.0 ? (arc_m - arc_[j]) / span : 0.0;
  double u = u0 + w * (u1 - u0);
  // One Newton step on the chord length from the table point: linear interpolation alone
  // leaves a small ripple in the speed (the parametric speed varies across a table step).
  const Eigen::Vector3d from = SegmentPoint(seg, u0);
  const double du = 1e-3 * (u1 - u0);
  const Eigen::Vector3d p = SegmentPoint(seg, u);
  const double local_speed =
      (SegmentPoint(seg, u + du) - SegmentPoint(seg, u - du)).norm() / (2.0 * du);
  if (local_speed > 0.0) {
    u = std::clamp(u + ((arc_m - arc_[j]) - (p - from).norm()) / local_speed, u0, u1);
  }
  return SegmentPoint(seg, u);
}

Eigen::Vector3d MotionPath::PathTangent(double arc_m) const {
  if (length_m_ <= 0.0) return Eigen::Vector3d::UnitX();
  const double h = 1e-4 * length_m_;
  const double a = std::clamp(arc_m - h, 0.0, length_m_);
  const double b = std::clamp(arc_m + h, 0.0, length_m_);
  const Eigen::Vector3d d = PathPoint(b) - PathPoint(a);
  return d.norm() > 0.0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitX();
}

double MotionPath::ArcAt(double t_s) const {
  if (move_s_ <= 0.0) return t_s > dwell_s_ ? length_m_ : 0.0;
  return length_m_ * MinimumJerk((t_s - dwell_s_) / move_s_);
}

MotionSample MotionPath::Nominal(double t_s) const {
  t_s = std::clamp(t_s, 0.0, duration_s());
  MotionSample out;
  out.t_s = t_s;
  out.position_m = PathPoint(ArcAt(t_s));
  const double s = move_s_ > 0.0 ? MinimumJerk((t_s - dwell_s_) / move_s_) : 1.0;
  out.orientation = start_.slerp(s, end_).normalized();
  return out;
}

MotionSample MotionPath::At(double t_s) const {
  MotionSample out = Nominal(t_s);
  const double t = out.t_s;
  for (const Sinusoid& s : tremor_) {
    out.position_m[s.axis] +=
        s.amplitude_m * std::sin(2.0 * kPiRad * s.frequency_hz * t + s.phase_rad);
  }
  const double norm = WiggleNormaliser();
  for (size_t i = 0; i < wiggle_t0_.size(); ++i) {
    const double u = (t - wiggle_t0_[i]) * options_.wiggle_frequency_hz;
    if (u > 0.0 && u < kWiggleCycles) {
      out.position_m += options_.wiggle_amplitude_m * norm * WiggleShape(u) * wiggle_dir_[i];
    }
  }
  return out;
}

std::vector<MotionSample> HumanMotion(const std::vector<Eigen::Vector3d>& via, double rate_hz,
                                      const MotionOptions& options, Rng& rng,
                                      const Eigen::Quaterniond& start,
                                      const Eigen::Quaterniond& end) {
  if (!IsFinite(rate_hz) || rate_hz <= 0.0) Fail("human motion: rate_hz must be > 0");
  const MotionPath path(via, options, rng, start, end);
  // Samples on the rate grid from 0 until the first one at or after the end (which lands on
  // the end pose, as the motion is clamped there).
  const auto last = static_cast<long>(std::ceil(path.duration_s() * rate_hz - 1e-9));
  std::vector<MotionSample> out;
  out.reserve(static_cast<size_t>(last) + 1);
  for (long k = 0; k <= last; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    MotionSample s = path.At(t);
    s.t_s = t;
    out.push_back(s);
  }
  return out;
}

std::vector<MotionSample> HumanMotionSamples(const std::vector<Eigen::Vector3d>& via,
                                             int num_samples, const MotionOptions& options,
                                             Rng& rng) {
  if (num_samples < 1) Fail("human motion: num_samples must be >= 1, got {}", num_samples);
  const MotionPath path(via, options, rng);
  std::vector<MotionSample> out;
  out.reserve(static_cast<size_t>(num_samples));
  for (int k = 0; k < num_samples; ++k) {
    const double t = num_samples == 1 ? 0.0 : path.duration_s() * k / (num_samples - 1);
    out.push_back(path.At(t));
  }
  return out;
}

}  // namespace pbdvr::synth
