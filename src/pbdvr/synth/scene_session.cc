#include "pbdvr/synth/scene_session.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::synth {
namespace {

constexpr double kDegToRad = 3.141592653589793 / 180.0;
constexpr double kDefaultCloseS = 0.3;  // closing / opening time of the default closure
// Fixed creation time of synthetic sessions: the same seed gives the same bytes.
constexpr const char* kSyntheticCreatedUtc = "1970-01-01T00:00:00Z";

int64_t SecondsToNs(double t) { return static_cast<int64_t>(std::llround(t * 1e9)); }

double SmoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// Smallest n with RecordTimeNs(n, rate) >= t_ns.
int64_t FirstRecordAtOrAfter(int64_t t_ns, double rate_hz) {
  auto n = static_cast<int64_t>(std::floor(static_cast<double>(t_ns) * rate_hz / 1e9));
  n = std::max<int64_t>(0, n - 1);
  while (RecordTimeNs(n, rate_hz) < t_ns) ++n;
  return n;
}

// Open and closed postures of the 22-sensor glove (degrees, PROTOCOLS.md sensor order).
constexpr double kOpen22[22] = {20, 5,  5, 30, 10, 10, 5, 10, 10, 5, 8,
                                10, 10, 5, 8,  10, 10, 5, 10, 5,  5, 0};
constexpr double kClosed22[22] = {55, 35, 30, 15, 55, 60, 35, 60, 65, 40, 2,
                                  60, 65, 40, 2,  55, 60, 35, 3,  20, 10, 0};
// The 18-sensor glove has no distal (DIP) sensors on the four fingers.
constexpr int kDistal22[4] = {6, 9, 13, 17};

void CheckDemonstration(const Demonstration& d, size_t index,
                        const std::map<std::string, const session::ObjectInfo*>& objects) {
  if (!d.world_from_receiver) Fail("demonstration {}: no receiver motion", index);
  if (!std::isfinite(d.duration_s) || d.duration_s <= 0.0) {
    Fail("demonstration {}: duration must be > 0 s, got {}", index, d.duration_s);
  }
  double last_release = -1.0;
  for (const auto& g : d.grasps) {
    if (!objects.count(g.object))
      Fail("demonstration {}: grasp of unknown object '{}'", index, g.object);
    if (!std::isfinite(g.grasp_s) || !std::isfinite(g.release_s) || g.grasp_s < 0.0 ||
        g.release_s <= g.grasp_s || g.release_s > d.duration_s) {
      Fail("demonstration {}: grasp of '{}' needs 0 <= grasp_s < release_s <= duration_s", index,
           g.object);
    }
    if (g.grasp_s < last_release) {
      Fail("demonstration {}: grasps must be in time order and not overlap", index);
    }
    last_release = g.release_s;
  }
}

}  // namespace

std::string SceneSessionOptions::Check() const {
  if (std::string p = tracker.Check(); !p.empty()) return "tracker: " + p;
  if (std::string p = glove.Check(); !p.empty()) return "glove: " + p;
  if (!std::isfinite(pause_between_demos_s) || pause_between_demos_s < 0.0) {
    return "pause_between_demos_s must be >= 0";
  }
  return {};
}

void SceneSessionOptions::Describe(OptionRegistry& r, std::string_view section) {
  tracker.Describe(r, std::string(section) + ".tracker");
  glove.Describe(r, std::string(section) + ".glove");
  r.Add(section, "with_glove", &with_glove, "write the glove device and its samples");
  r.Add(section, "pause_between_demos_s", &pause_between_demos_s,
        "devices off while the workspace is reset between demonstrations (s)");
}

std::vector<double> HandPosture(double closure, int sensors) {
  if (sensors != 18 && sensors != 22)
    Fail("hand posture: sensors must be 18 or 22, got {}", sensors);
  if (!std::isfinite(closure)) Fail("hand posture: closure is not finite");
  const double c = std::clamp(closure, 0.0, 1.0);
  std::vector<double> out;
  for (int s = 0; s < 22; ++s) {
    if (sensors == 18 &&
        std::find(std::begin(kDistal22), std::end(kDistal22), s) != std::end(kDistal22)) {
      continue;
    }
    out.push_back(((1.0 - c) * kOpen22[s] + c * kClosed22[s]) * kDegToRad);
  }
  return out;
}

SceneSessionResult WriteSceneDemonstrations(session::SessionWriter& writer, const SceneSetup& setup,
                                            const std::vector<Demonstration>& demos,
                                            const SceneSessionOptions& options, Rng& rng,
                                            int64_t start_ns) {
  if (std::string p = options.Check(); !p.empty()) Fail("scene session options: {}", p);
  if (demos.empty()) Fail("scene session: no demonstrations");
  if (!setup.world_from_transmitter.matrix().allFinite()) {
    Fail("scene session: world_from_transmitter is not finite");
  }
  std::map<std::string, const session::ObjectInfo*> objects;
  for (const auto& o : setup.objects) {
    if (o.name.empty()) Fail("scene session: an object has no name");
    if (!objects.emplace(o.name, &o).second) Fail("scene session: object '{}' twice", o.name);
    if (!o.initial_pose.matrix().allFinite())
      Fail("scene session: pose of '{}' is not finite", o.name);
  }
  for (size_t i = 0; i < demos.size(); ++i) CheckDemonstration(demos[i], i, objects);

  const FastrakModel& fm = options.tracker;
  const CyberGloveModel& gm = options.glove;
  const uint64_t stream_seed = rng.NextU64();
  Rng tracker_rng = Rng::Derive(stream_seed, 1);
  Rng glove_rng = Rng::Derive(stream_seed, 2);

  writer.AddFrame({"transmitter", "world", setup.world_from_transmitter});
  for (const auto& o : setup.objects) writer.AddObject(o);
  session::DeviceInfo tracker;
  tracker.kind = "tracker";
  tracker.model = "FASTRAK";
  tracker.port = "synth";
  tracker.rate_hz = fm.rate_hz;
  tracker.config_json = fmt::format(
      R"({{"stations":[1],"active_stations":1,"receiver":"glove wrist","latency_s":{},)"
      R"("position_noise_rms_m":{},"angle_noise_rms_rad":{},"position_resolution_m":{},)"
      R"("angle_resolution_rad":{},"drop_probability":{}}})",
      fm.latency_s, fm.position_noise_rms_m, fm.angle_noise_rms_rad, fm.position_resolution_m,
      fm.angle_resolution_rad, fm.drop_probability);
  const int64_t tracker_id = writer.AddDevice(tracker);
  int64_t glove_id = -1;
  std::vector<session::Calibration> calib;
  if (options.with_glove) {
    session::DeviceInfo glove;
    glove.kind = "glove";
    glove.model = fmt::format("CyberGlove {}", gm.sensors);
    glove.port = "synth";
    glove.rate_hz = gm.rate_hz;
    glove.config_json =
        fmt::format(R"({{"sensors":{},"mask":"{}","hand":"right","repeatability_rad":{},)"
                    R"("drop_probability":{}}})",
                    gm.sensors, gm.sensors == 22 ? "0x7FFF7F" : "0x7BBB3F", gm.repeatability_rad,
                    gm.drop_probability);
    glove_id = writer.AddDevice(glove);
    calib = DefaultGloveCalibration(glove_id, gm.sensors, gm.resolution_rad);
    for (const auto& c : calib) writer.AddCalibration(c);
  }

  const Eigen::Isometry3d transmitter_from_world = setup.world_from_transmitter.inverse();
  SceneSessionResult result;
  std::map<std::string, Eigen::Isometry3d> current;  // object poses as they are now
  for (const auto& o : setup.objects) current[o.name] = o.initial_pose;

  int64_t t_start = start_ns;
  int64_t first_ns = start_ns, last_ns = start_ns;
  for (size_t k = 0; k < demos.size(); ++k) {
    const Demonstration& demo = demos[k];
    const int64_t t_end = t_start + SecondsToNs(demo.duration_s);
    const std::string demo_json = fmt::format(R"({{"demo":{}}})", k);
    writer.AddEvent({t_start, "trial_start", "", demo_json});
    writer.AddEvent({t_end, "trial_end", "", demo_json});
    result.events += 2;
    // The workspace is reset before each demonstration (thesis 4.3).
    std::set<std::string> held;
    for (const auto& g : demo.grasps) held.insert(g.object);
    for (const auto& [name, pose] : demo.object_start) {
      if (!objects.count(name))
        Fail("demonstration {}: start pose of unknown object '{}'", k, name);
      if (!pose.matrix().allFinite())
        Fail("demonstration {}: start pose of '{}' is not finite", k, name);
      current[name] = pose;
      writer.AddObjectPose({t_start, name, pose});
      ++result.object_poses;
    }
    for (const auto& name : held) {
      if (demo.object_start.count(name)) continue;
      const bool moved = current[name].matrix() != objects[name]->initial_pose.matrix();
      current[name] = objects[name]->initial_pose;
      if (moved) {
        writer.AddObjectPose({t_start, name, current[name]});
        ++result.object_poses;
      }
    }
    for (const auto& g : demo.grasps) {
      writer.AddEvent({t_start + SecondsToNs(g.grasp_s), "grasp", g.object, demo_json});
      writer.AddEvent({t_start + SecondsToNs(g.release_s), "release", g.object, demo_json});
      result.events += 2;
    }
    for (session::Event e : demo.events) {
      e.t_ns += t_start;
      writer.AddEvent(e);
      ++result.events;
    }

    // Tracker: records on the device's clock; each pose measured through the FASTRAK model.
    size_t next_grasp = 0;
    bool holding = false;
    Eigen::Isometry3d receiver_from_object = Eigen::Isometry3d::Identity();
    int64_t last_delivered = -1, last_dropped = -1;
    for (int64_t n = FirstRecordAtOrAfter(t_start, fm.rate_hz);; ++n) {
      const int64_t t = RecordTimeNs(n, fm.rate_hz);
      if (t > t_end) break;
      const bool dropped = tracker_rng.Bernoulli(fm.drop_probability);
      const double t_local = static_cast<double>(t - t_start) * 1e-9;
      const Eigen::Isometry3d world_from_receiver = demo.world_from_receiver(t_local);
      if (!world_from_receiver.matrix().allFinite()) {
        Fail("demonstration {}: receiver pose at t = {:.3f} s is not finite", k, t_local);
      }
      session::TrackerSample s =
          MeasureTracker(transmitter_from_world * world_from_receiver, t, 1, fm, tracker_rng);
      s.device_id = tracker_id;
      if (dropped) {
        ++result.dropped_tracker;
        last_dropped = s.t_ns;
        continue;
      }
      if (last_dropped > last_delivered && last_delivered >= 0) {
        writer.AddGap({tracker_id, last_delivered, s.t_ns, "dropped"});
      }
      last_delivered = s.t_ns;
      writer.AddTrackerSample(s);
      ++result.tracker_samples;

      // Grasp state by the record's time stamp; the object rides on the measured receiver.
      if (holding && s.t_ns > t_start + SecondsToNs(demo.grasps[next_grasp].release_s)) {
        holding = false;
        ++next_grasp;
      }
      if (!holding && next_grasp < demo.grasps.size() &&
          s.t_ns >= t_start + SecondsToNs(demo.grasps[next_grasp].grasp_s)) {
        if (s.t_ns <= t_start + SecondsToNs(demo.grasps[next_grasp].release_s)) {
          const Eigen::Isometry3d world_from_receiver_measured =
              setup.world_from_transmitter * s.transmitter_from_receiver();
          receiver_from_object =
              world_from_receiver_measured.inverse() * current[demo.grasps[next_grasp].object];
          holding = true;
        } else {
          ++next_grasp;  // every record inside this grasp was dropped: the object stays
        }
      }
      if (holding) {
        const std::string& name = demo.grasps[next_grasp].object;
        current[name] =
            setup.world_from_transmitter * s.transmitter_from_receiver() * receiver_from_object;
        writer.AddObjectPose({s.t_ns, name, current[name]});
        ++result.object_poses;
      }
    }
    if (last_dropped > last_delivered && last_delivered >= 0) {
      writer.AddGap({tracker_id, last_delivered, last_dropped, "dropped"});
    }
    last_ns = std::max(last_ns, std::max(last_delivered, t_end));

    // Glove: the posture the closure asks for, through the CyberGlove model.
    if (options.with_glove) {
      auto closure = demo.closure;
      if (!closure) {
        const auto grasps = demo.grasps;
        closure = [grasps](double t) {
          double c = 0.0;
          for (const auto& g : grasps) {
            if (t <= g.release_s) {
              c = std::max(c, SmoothStep((t - (g.grasp_s - kDefaultCloseS)) / kDefaultCloseS));
            } else {
              c = std::max(c, 1.0 - SmoothStep((t - g.release_s) / kDefaultCloseS));
            }
          }
          return c;
        };
      }
      last_delivered = -1;
      last_dropped = -1;
      for (int64_t n = FirstRecordAtOrAfter(t_start, gm.rate_hz);; ++n) {
        const int64_t t = RecordTimeNs(n, gm.rate_hz);
        if (t > t_end) break;
        const bool dropped = glove_rng.Bernoulli(gm.drop_probability);
        const double t_local = static_cast<double>(t - t_start) * 1e-9;
        const session::GloveSample g = MeasureGlove(HandPosture(closure(t_local), gm.sensors), t,
                                                    glove_id, calib, gm, glove_rng);
        if (dropped) {
          ++result.dropped_glove;
          last_dropped = t;
          continue;
        }
        if (last_dropped > last_delivered && last_delivered >= 0) {
          writer.AddGap({glove_id, last_delivered, t, "dropped"});
        }
        last_delivered = t;
        writer.AddGloveSample(g);
        ++result.glove_samples;
      }
      if (last_dropped > last_delivered && last_delivered >= 0) {
        writer.AddGap({glove_id, last_delivered, last_dropped, "dropped"});
      }
    }
    writer.MaybeCommit();

    if (k + 1 < demos.size()) {
      const int64_t next = t_end + SecondsToNs(options.pause_between_demos_s);
      if (next > t_end) {
        writer.AddGap({tracker_id, t_end, next, "between_trials"});
        if (options.with_glove) writer.AddGap({glove_id, t_end, next, "between_trials"});
      }
      t_start = next;
    }
  }
  result.demonstrations = static_cast<int>(demos.size());
  result.duration_s = static_cast<double>(last_ns - first_ns) * 1e-9;
  return result;
}

SceneSessionResult WriteSceneSession(const std::string& path, bool overwrite,
                                     const SceneSetup& setup,
                                     const std::vector<Demonstration>& demos,
                                     const SceneSessionOptions& options, uint64_t seed) {
  if (path.empty()) throw Error("no output path given");
  if (!overwrite && std::filesystem::exists(path)) {
    Fail("{}: already exists (use --overwrite to replace it)", path);
  }
  session::WriterOptions wo;
  wo.overwrite = overwrite;
  wo.atomic = true;
  auto writer = session::SessionWriter::Create(path, wo);
  writer->SetMeta("created_utc", kSyntheticCreatedUtc);
  writer->SetMeta("rig", "synthetic");
  writer->SetMeta("subject", "synthetic");
  writer->SetMeta("hand", "right");
  writer->SetMeta("seed", std::to_string(seed));
  for (const auto& [key, value] : setup.meta) writer->SetMeta(key, value);
  Rng rng(seed);
  SceneSessionResult r = WriteSceneDemonstrations(*writer, setup, demos, options, rng, 0);
  writer->Close();
  r.summary = fmt::format(
      "wrote {}: {} demonstration{}, {:.2f} s, {} tracker samples at {:g} Hz, {} glove samples "
      "at {:g} Hz, {} object poses, {} events, {} dropped records",
      path, r.demonstrations, r.demonstrations == 1 ? "" : "s", r.duration_s, r.tracker_samples,
      options.tracker.rate_hz, r.glove_samples, options.with_glove ? options.glove.rate_hz : 0.0,
      r.object_poses, r.events, r.dropped_tracker + r.dropped_glove);
  return r;
}

Demonstration MakePickAndPlace(const PickAndPlace& spec, const SceneSetup& setup, Rng& rng) {
  const session::ObjectInfo* object = nullptr;
  for (const auto& o : setup.objects) {
    if (o.name == spec.object) object = &o;
  }
  if (!object) Fail("pick-and-place: unknown object '{}'", spec.object);
  if (spec.object_via.size() < 2) Fail("pick-and-place: object path needs at least 2 points");
  const Eigen::Isometry3d world_from_object = object->initial_pose;
  if ((spec.object_via.front() - world_from_object.translation()).norm() > 0.01) {
    Fail("pick-and-place: object path of '{}' does not start where the object rests", spec.object);
  }
  if (!(spec.grasp_hold_s > 0.0) || !(spec.release_hold_s > 0.0)) {
    Fail("pick-and-place: hold times must be > 0 s");
  }
  for (const MotionOptions* m : {&spec.reach_motion, &spec.transport_motion}) {
    if (std::string p = m->Check(); !p.empty()) Fail("pick-and-place motion: {}", p);
  }
  // Receiver path while carrying: the object's path with the grip offset (orientation fixed).
  const Eigen::Isometry3d world_from_receiver_grasp = world_from_object * spec.object_from_receiver;
  const Eigen::Quaterniond q(world_from_receiver_grasp.rotation());
  const Eigen::Vector3d offset =
      world_from_object.rotation() * spec.object_from_receiver.translation();
  std::vector<Eigen::Vector3d> carry;
  carry.push_back(world_from_receiver_grasp.translation());
  for (size_t i = 1; i < spec.object_via.size(); ++i) carry.push_back(spec.object_via[i] + offset);

  // Tremor is drawn once for the whole demonstration (continuous across phases); the phases
  // themselves are tremor-free.
  MotionOptions reach = spec.reach_motion, transport = spec.transport_motion;
  reach.tremor_rms_m = 0.0;
  transport.tremor_rms_m = 0.0;
  const Eigen::Vector3d grasp_p = carry.front();
  auto reach_path = std::make_shared<MotionPath>(
      std::vector<Eigen::Vector3d>{grasp_p + spec.reach_from_m, grasp_p}, reach, rng);
  auto carry_path = std::make_shared<MotionPath>(carry, transport, rng);
  const Eigen::Vector3d release_p = carry_path->Nominal(carry_path->duration_s()).position_m;
  auto withdraw_path = std::make_shared<MotionPath>(
      std::vector<Eigen::Vector3d>{release_p, release_p + spec.withdraw_to_m}, reach, rng);

  const double t_reach = reach_path->duration_s();
  const double t_grasp = t_reach + spec.grasp_hold_s;
  const double t_release = t_grasp + carry_path->duration_s();
  const double t_withdraw = t_release + spec.release_hold_s;
  const double t_end = t_withdraw + withdraw_path->duration_s();

  MotionOptions tremor_only;
  tremor_only.tremor_rms_m = spec.transport_motion.tremor_rms_m;
  tremor_only.tremor_frequency_hz = spec.transport_motion.tremor_frequency_hz;
  tremor_only.wiggle_rate_hz = 0.0;
  tremor_only.dwell_s = 0.5 * t_end;
  auto tremor = std::make_shared<MotionPath>(
      std::vector<Eigen::Vector3d>{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}, tremor_only,
      rng);

  Demonstration d;
  d.duration_s = t_end;
  d.grasps.push_back({spec.object, t_grasp, t_release});
  d.world_from_receiver = [=](double t) {
    Eigen::Vector3d p;
    if (t < t_reach) {
      p = reach_path->At(t).position_m;
    } else if (t < t_grasp) {
      p = grasp_p;
    } else if (t < t_release) {
      p = carry_path->At(t - t_grasp).position_m;
    } else if (t < t_withdraw) {
      p = release_p;
    } else {
      p = withdraw_path->At(t - t_withdraw).position_m;
    }
    p += tremor->At(t).position_m;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translate(p);
    pose.rotate(q);
    return pose;
  };
  const double close_s = 0.8 * spec.grasp_hold_s, open_s = 0.8 * spec.release_hold_s;
  d.closure = [=](double t) {
    if (t < t_grasp) return SmoothStep((t - t_reach) / close_s);
    if (t < t_release) return 1.0;
    return 1.0 - SmoothStep((t - t_release) / open_s);
  };
  return d;
}

}  // namespace pbdvr::synth
