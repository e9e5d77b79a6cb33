#include "pbdvr/synth/emulator_sources.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "pbdvr/capture/glove_calibration.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/device_noise.h"
#include "pbdvr/synth/motion.h"

namespace pbdvr::synth {
namespace {

namespace cg = devices::cyberglove;

// The time since the first call: the emulator asks a source only for records it sends, so the
// first call is the device's first record. Sources are called on the emulator's one thread.
class FirstRecordClock {
 public:
  int64_t operator()(int64_t t_ns) {
    if (origin_ns_ < 0) origin_ns_ = t_ns;
    return t_ns - origin_ns_;
  }

 private:
  int64_t origin_ns_ = -1;
};

// Index of the sample in effect at `t` (the last one at or before it) in a time-sorted vector.
template <typename Sample>
const Sample& SampleAt(const std::vector<Sample>& samples, int64_t t) {
  auto it = std::upper_bound(samples.begin(), samples.end(), t,
                             [](int64_t v, const Sample& s) { return v < s.t_ns; });
  return it == samples.begin() ? *it : *(it - 1);
}

// `t` since the first record mapped into one loop over [first, last] of the samples.
template <typename Sample>
int64_t Looped(const std::vector<Sample>& samples, int64_t t) {
  const int64_t t0 = samples.front().t_ns;
  const int64_t span = std::max<int64_t>(samples.back().t_ns - t0, 1);
  return t0 + t % span;
}

cg::Calibration SessionGloveCalibration(const session::SessionReader& r, int64_t device_id,
                                        int sensors) {
  cg::Calibration c = cg::Calibration::Default(sensors);
  for (const auto& row : r.Calibrations()) {
    if (row.device_id != device_id || row.sensor < 0 || row.sensor >= sensors) continue;
    c.offset[static_cast<size_t>(row.sensor)] = row.offset;
    c.gain[static_cast<size_t>(row.sensor)] = row.gain;
  }
  const auto meta = r.Meta();
  const auto hand = meta.find("hand");
  c.right_handed = hand == meta.end() || hand->second != "left";
  return c;
}

}  // namespace

devices::GloveSource SyntheticGloveSource(int sensors, uint64_t random_seed) {
  auto rng = std::make_shared<Rng>(Rng::Derive(random_seed, 71));
  CyberGloveModel model;
  model.sensors = sensors;
  const auto calib = DefaultGloveCalibration(1, sensors);
  return [rng, model, calib, sensors, clock = FirstRecordClock()](int64_t t_ns) mutable {
    const int64_t t_since_ns = clock(t_ns);
    const double t = static_cast<double>(t_since_ns) * 1e-9;
    const double closure = 0.5 - 0.5 * std::cos(2 * 3.141592653589793 * t / 4.0);
    std::vector<double> angles(static_cast<size_t>(sensors));
    for (int i = 0; i < sensors; ++i) {
      const int j = cg::SensorToAngleIndex(sensors, i);
      const bool flexion =
          (j >= 4 && j <= 9) || (j >= 11 && j <= 13) || (j >= 15 && j <= 17) || j == 1 || j == 2;
      angles[static_cast<size_t>(i)] = flexion ? 1.2 * closure : 0.1 * closure;
    }
    return MeasureGlove(angles, t_since_ns, 1, calib, model, *rng).raw;
  };
}

devices::TrackerSource SyntheticTrackerSource(uint64_t random_seed) {
  Rng rng = Rng::Derive(random_seed, 72);
  MotionOptions mo;
  mo.dwell_s = 0.3;
  const std::vector<Eigen::Vector3d> out = {
      {0.30, -0.15, 0.10}, {0.40, 0.00, 0.25}, {0.30, 0.15, 0.10}};
  const std::vector<Eigen::Vector3d> back(out.rbegin(), out.rend());
  auto path = std::make_shared<std::vector<MotionSample>>(HumanMotion(out, 120.0, mo, rng));
  const auto ret = HumanMotion(back, 120.0, mo, rng);
  path->insert(path->end(), ret.begin(), ret.end());
  auto noise = std::make_shared<Rng>(Rng::Derive(random_seed, 73));
  return [path, noise, clock = FirstRecordClock()](int station, int64_t t_ns) mutable {
    const int64_t t_since_ns = clock(t_ns);
    const size_t i =
        static_cast<size_t>(static_cast<double>(t_since_ns) * 1e-9 * 120.0) % path->size();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = (*path)[i].position_m + Eigen::Vector3d(0, 0.05 * (station - 1), 0);
    pose.linear() = (*path)[i].orientation.toRotationMatrix();
    return MeasureTracker(pose, t_since_ns, station, FastrakModel{}, *noise)
        .transmitter_from_receiver();
  };
}

std::string CheckReplaySensors(int sensors, const std::string& session_path, int session_sensors) {
  if (sensors == 0 || sensors == session_sensors) return {};
  return fmt::format("--sensors {} but {} holds a {}-sensor glove", sensors, session_path,
                     session_sensors);
}

ReplayedGlove ReplayGloveSource(const std::string& session_path, int sensors) {
  const session::SessionReader r(session_path);
  auto samples = std::make_shared<std::vector<session::GloveSample>>(r.GloveSamples());
  if (samples->empty()) Fail("{}: no glove samples to replay", session_path);
  const int n = static_cast<int>(samples->front().raw.size());
  if (n != 18 && n != 22) {
    Fail("{}: glove samples have {} raw values (18 or 22 expected)", session_path, n);
  }
  if (const std::string why = CheckReplaySensors(sensors, session_path, n); !why.empty()) {
    throw Error(why);
  }
  ReplayedGlove out;
  out.sensors = n;
  out.calibration = SessionGloveCalibration(r, samples->front().device_id, n);
  out.source = [samples, clock = FirstRecordClock()](int64_t t_ns) mutable {
    return SampleAt(*samples, Looped(*samples, clock(t_ns))).raw;
  };
  return out;
}

devices::TrackerSource ReplayTrackerSource(const std::string& session_path, int stations) {
  const session::SessionReader r(session_path);
  auto per = std::make_shared<std::vector<std::vector<session::TrackerSample>>>();
  for (int st = 1; st <= stations; ++st) {
    per->push_back(r.TrackerSamples({}, std::nullopt, st));
    if (per->back().empty()) {
      if (st == 1) Fail("{}: no tracker samples to replay", session_path);
      per->back() = per->front();  // more stations than recorded: repeat station 1
    }
  }
  // One clock for every station: their records interleave on one line from one first record.
  return [per, clock = FirstRecordClock()](int station, int64_t t_ns) mutable {
    const auto& s = (*per)[static_cast<size_t>(station - 1)];
    return SampleAt(s, Looped(s, clock(t_ns))).transmitter_from_receiver();
  };
}

std::string CheckPostureHold(double hold_s) {
  // calibrate glove allows settle_s and hold_s up to 60 s each: one posture at most 120 s.
  if (hold_s > 0 && hold_s <= 120) return {};
  return fmt::format("--postures {}: the hold time must be in (0, 120] s", hold_s);
}

devices::GloveSource PostureGloveSource(const cg::Calibration& calibration, int sensors,
                                        double hold_s) {
  if (const std::string why = CheckPostureHold(hold_s); !why.empty()) throw Error(why);
  if (const std::string p = calibration.Check(sensors); !p.empty()) throw Error(p);
  const auto& postures = capture::StandardPostures();
  auto raws = std::make_shared<std::vector<std::vector<uint8_t>>>();
  for (const auto& p : postures) raws->push_back(cg::AnglesToRaw(p.angles_rad, calibration));
  const auto hold_ns = static_cast<int64_t>(std::llround(hold_s * 1e9));
  return [raws, hold_ns, clock = FirstRecordClock()](int64_t t_ns) mutable {
    const int64_t k = clock(t_ns) / hold_ns;
    return (*raws)[static_cast<size_t>(k % static_cast<int64_t>(raws->size()))];
  };
}

}  // namespace pbdvr::synth
