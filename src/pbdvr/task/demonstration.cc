#include "pbdvr/task/demonstration.h"

#include <algorithm>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/progress.h"

namespace pbdvr::task {

scene::Scene SessionScene(const session::SessionReader& reader, const std::string& scene_path) {
  if (!scene_path.empty()) return scene::ReadScene(scene_path);
  const auto objects = reader.Objects();
  if (objects.empty()) {
    Fail("{}: the session has no objects: give the scene with --scene FILE", reader.path());
  }
  return scene::SceneFromSessionObjects(objects, reader.path() + " (objects)");
}

Eigen::Isometry3d SessionWorldFromTransmitter(const session::SessionReader& reader) {
  const auto t = reader.Transform("world", "transmitter");
  if (!t) {
    Fail(
        "{}: the session has no world_from_transmitter frame (run 'pbdvr calibrate "
        "registration' and store it)",
        reader.path());
  }
  return *t;
}

std::vector<scene::HandFrame> SessionHandFrames(const session::SessionReader& reader,
                                                const Eigen::Isometry3d& world_from_transmitter,
                                                const hand::HandModelOptions& hand_options) {
  std::optional<int64_t> tracker_id, glove_id;
  for (const auto& d : reader.Devices()) {
    if (d.kind == "tracker" && !tracker_id) tracker_id = d.id;
    if (d.kind == "glove" && !glove_id) glove_id = d.id;
  }
  if (!tracker_id || reader.CountTrackerSamples(tracker_id) == 0) {
    Fail("{}: the session has no tracker data", reader.path());
  }
  if (!glove_id || reader.CountGloveSamples(glove_id) == 0) {
    Fail("{}: the session has no glove data", reader.path());
  }
  auto tracker = reader.TrackerSamples({}, tracker_id);
  int station = tracker.front().station;
  for (const auto& s : tracker) station = std::min(station, s.station);
  const auto glove = reader.GloveSamples({}, glove_id);
  std::vector<scene::HandFrame> frames;
  frames.reserve(tracker.size());
  size_t g = 0;
  for (const auto& s : tracker) {
    if (s.station != station) continue;
    while (g + 1 < glove.size() && glove[g + 1].t_ns <= s.t_ns) ++g;
    scene::HandFrame f;
    f.t_ns = s.t_ns;
    if (!s.position_m.allFinite() || !s.orientation.coeffs().allFinite()) {
      Fail("{}: tracker sample at t = {} ns is not finite", reader.path(), s.t_ns);
    }
    f.world_from_receiver = world_from_transmitter * s.transmitter_from_receiver();
    f.joints = hand::JointsFromGlove(
        glove[g].angles_rad, hand_options,
        fmt::format("{}: glove sample at t = {} ns", reader.path(), glove[g].t_ns));
    frames.push_back(f);
  }
  return frames;
}

LoadedDemonstration LoadDemonstration(const std::string& path, const LoadOptions& options) {
  const session::SessionReader reader(path);
  LoadedDemonstration out;
  out.demo.scene = SessionScene(reader, options.scene_path);
  (void)out.demo.scene.Table();
  std::vector<session::Event> events;
  for (const auto& e : reader.Events()) {
    if (e.kind == "grasp" || e.kind == "release") events.push_back(e);
  }
  if (!events.empty() && !options.recompute) {
    out.demo.events = events;
    out.demo.poses = reader.ObjectPoses();
    return out;
  }
  const Eigen::Isometry3d world_from_transmitter = options.world_from_transmitter
                                                       ? *options.world_from_transmitter
                                                       : SessionWorldFromTransmitter(reader);
  const auto frames = SessionHandFrames(reader, world_from_transmitter, options.hand);
  const hand::HandModel model(options.hand);
  out.grasping = scene::RunVirtualGrasping(options.grasp, out.demo.scene, model, frames);
  out.recomputed = true;
  out.demo.events = out.grasping->events;
  out.demo.poses = out.grasping->poses;
  return out;
}

}  // namespace pbdvr::task
