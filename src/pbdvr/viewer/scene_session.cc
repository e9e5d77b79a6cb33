// A session in the viewer: scene objects, the virtual hand (hand model, eq. 2.4) driven by the
// glove and the hand tracker, every tracker station, the grasped objects moving with the hand
// (the virtual grasping of `pbdvr grasping`), contacts on the phalanges, and the timeline.

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/time.h"
#include "pbdvr/session/session.h"
#include "pbdvr/task/demonstration.h"
#include "pbdvr/task/recognition.h"
#include "pbdvr/viewer/document_builder.h"

namespace pbdvr::viewer {
namespace {

// Events, object poses and contacts as `pbdvr tasks` takes them: the session's own when it has
// grasp events (written by `pbdvr grasping` or a live capture), else virtual grasping now.
struct Grasping {
  std::vector<session::Event> events;
  std::vector<session::ObjectPose> poses;
  std::vector<session::Contact> contacts;
  std::string note;
};

Grasping SessionGrasping(const session::SessionReader& reader, const scene::Scene* sc,
                         const hand::HandModel& model, const std::vector<scene::HandFrame>& frames,
                         const ViewOptions& options) {
  Grasping g;
  for (const auto& e : reader.Events()) {
    if (e.kind == "grasp" || e.kind == "release") g.events.push_back(e);
  }
  if (!g.events.empty() || !sc || frames.empty()) {
    g.poses = reader.ObjectPoses();
    g.contacts = reader.Contacts();
    g.note = fmt::format("{} grasp/release events from the session", g.events.size());
    return g;
  }
  auto result = scene::RunVirtualGrasping(options.grasp, *sc, model, frames);
  g.events = std::move(result.events);
  g.poses = std::move(result.poses);
  g.contacts = std::move(result.contacts);
  g.note = "virtual grasping: " + result.summary;
  return g;
}

std::vector<size_t> KeptFrames(const std::vector<scene::HandFrame>& frames, double rate_hz,
                               std::vector<double>* t_s) {
  std::vector<double> all;
  all.reserve(frames.size());
  for (const auto& f : frames) all.push_back(NsToSeconds(f.t_ns));
  const auto kept = DecimateIndices(all, rate_hz);
  for (size_t i : kept) t_s->push_back(all[i]);
  return kept;
}

// Contact intervals per hand part: consecutive contact times closer than `join_s` are one run.
std::map<std::string, std::vector<std::pair<double, double>>> ContactRuns(
    const std::vector<session::Contact>& contacts, double join_s) {
  std::map<std::string, std::vector<double>> times;
  for (const auto& c : contacts) times[c.hand_part].push_back(NsToSeconds(c.t_ns));
  std::map<std::string, std::vector<std::pair<double, double>>> runs;
  for (auto& [part, t] : times) {
    std::sort(t.begin(), t.end());
    auto& r = runs[part];
    for (double x : t) {
      if (r.empty() || x - r.back().second > join_s) {
        r.emplace_back(x, x);
      } else {
        r.back().second = x;
      }
    }
  }
  return runs;
}

void AddHand(DocumentBuilder& b, const hand::HandModel& model,
             const std::vector<scene::HandFrame>& frames, const std::vector<size_t>& kept,
             const std::string& clock, const std::vector<session::Contact>& contacts) {
  b.AddLayer("hand", "Virtual hand");
  std::vector<std::vector<double>> tracks;
  hand::HandPose first;
  for (size_t k = 0; k < kept.size(); ++k) {
    const auto& f = frames[kept[k]];
    const hand::HandPose pose = model.Pose(f.joints, f.world_from_receiver);
    if (k == 0) {
      first = pose;
      tracks.resize(pose.segments.size());
    }
    for (size_t s = 0; s < pose.segments.size(); ++s) {
      const auto v = PoseVector(HandSegmentNodePose(pose.segments[s]));
      tracks[s].insert(tracks[s].end(), v.begin(), v.end());
    }
  }
  // Contacts are logged every frame they hold: gaps longer than two frame periods split runs.
  const double period = frames.size() > 1 ? NsToSeconds(frames.back().t_ns - frames.front().t_ns) /
                                                static_cast<double>(frames.size() - 1)
                                          : 0.0;
  const auto runs = ContactRuns(contacts, 2.0 * period + 1e-9);
  for (size_t s = 0; s < first.segments.size(); ++s) {
    const auto& seg = first.segments[s];
    Json node = {{"id", "hand/" + seg.name},
                 {"layer", "hand"},
                 {"label", seg.name},
                 {"shape", HandSegmentShape(seg)},
                 {"color", "#e8b894"},
                 {"pose", PoseVector(HandSegmentNodePose(seg))},
                 {"track", {{"clock", clock}, {"poses", b.Numbers(tracks[s])}}},
                 {"info", {{"part", seg.name}, {"length_m", seg.length_m}}}};
    Json highlights = Json::array();
    if (const auto it = runs.find(seg.name); it != runs.end()) {
      for (const auto& [t0, t1] : it->second) {
        highlights.push_back({{"t0_s", t0}, {"t1_s", t1}, {"color", "#ffd700"}});
      }
    }
    node["highlights"] = std::move(highlights);
    b.AddNode(std::move(node));
  }
  b.AddLegend("contact on a phalanx", "#ffd700");
}

// Display indices of an object's poses: each run of poses (a grasp, logged every frame) is
// decimated on its own so that its first and last poses stay, the last being the released
// (snapped) pose the object then keeps. Runs are split where poses are further apart than a
// display period.
std::vector<size_t> KeptPoses(const std::vector<double>& t, double rate_hz) {
  std::vector<size_t> kept;
  size_t begin = 0;
  for (size_t i = 1; i <= t.size(); ++i) {
    if (i < t.size() && t[i] - t[i - 1] <= 1.0 / rate_hz) continue;
    const std::vector<double> run(t.begin() + begin, t.begin() + i);
    for (size_t k : DecimateIndices(run, rate_hz)) kept.push_back(begin + k);
    begin = i;
  }
  return kept;
}

// Objects that move get a track on their own clock: the grasping's poses (held still between
// runs: the page interpolates between a release and the next grasp, which start at the same
// pose). Most of a long session an object rests, so this is far smaller than the hand clock.
void AddObjectTracks(DocumentBuilder& b, const std::map<std::string, std::string>& ids,
                     const std::vector<session::ObjectPose>& poses, const std::string& prefix) {
  std::map<std::string, std::vector<const session::ObjectPose*>> by_object;
  for (const auto& p : poses) by_object[p.object].push_back(&p);
  for (auto& [object, list] : by_object) {
    std::stable_sort(list.begin(), list.end(),
                     [](const auto* a, const auto* c) { return a->t_ns < c->t_ns; });
    // One pose per time: the later row wins (a release's snapped pose over the frame's).
    std::vector<const session::ObjectPose*> unique;
    for (const auto* p : list) {
      if (!unique.empty() && unique.back()->t_ns == p->t_ns)
        unique.back() = p;
      else
        unique.push_back(p);
    }
    const auto it = ids.find(object);
    if (it == ids.end() || unique.size() < 2) continue;
    Json* node = nullptr;
    for (auto& n : b.Nodes()) {
      if (n["id"] == it->second) node = &n;
    }
    if (!node) continue;
    std::vector<double> t;
    for (const auto* p : unique) t.push_back(NsToSeconds(p->t_ns));
    std::vector<double> kept_t, track;
    for (size_t i : KeptPoses(t, b.options().rate_hz)) {
      kept_t.push_back(t[i]);
      const auto v = PoseVector(unique[i]->world_from_object);
      track.insert(track.end(), v.begin(), v.end());
    }
    const std::string clock = b.AddClock(prefix + "/" + object, kept_t);
    (*node)["track"] = {{"clock", clock}, {"poses", b.Numbers(track)}};
  }
}

void AddStations(DocumentBuilder& b, const session::SessionReader& reader,
                 const Eigen::Isometry3d& world_from_transmitter, const std::string& prefix) {
  b.AddLayer("stations", "Tracker stations");
  for (const auto& d : reader.Devices()) {
    if (d.kind != "tracker") continue;
    std::map<int, std::pair<std::vector<double>, std::vector<Eigen::Isometry3d>>> stations;
    reader.ForEachTrackerSample(
        [&](const session::TrackerSample& s) {
          auto& [t, p] = stations[s.station];
          t.push_back(NsToSeconds(s.t_ns));
          p.push_back(world_from_transmitter * s.transmitter_from_receiver());
        },
        {}, d.id);
    for (const auto& [station, tp] : stations) {
      const auto& [t, p] = tp;
      std::vector<double> kept_t, track;
      for (size_t i : DecimateIndices(t, b.options().rate_hz)) {
        kept_t.push_back(t[i]);
        const auto v = PoseVector(p[i]);
        track.insert(track.end(), v.begin(), v.end());
      }
      const std::string name = fmt::format("station {} (device {})", station, d.id);
      const std::string clock =
          b.AddClock(fmt::format("{}/station{}_{}", prefix, d.id, station), kept_t);
      b.AddNode({{"id", fmt::format("stations/{}_{}", d.id, station)},
                 {"layer", "stations"},
                 {"label", name},
                 {"shape", {{"type", "sphere"}, {"radius_m", 0.008}}},
                 {"color", PaletteColor(static_cast<size_t>(station))},
                 {"pose", std::vector<double>(track.begin(), track.begin() + 7)},
                 {"track", {{"clock", clock}, {"poses", b.Numbers(track)}}},
                 {"info", {{"device", d.model}, {"station", station}, {"samples", t.size()}}}});
    }
  }
}

void AddTimeline(DocumentBuilder& b, const session::SessionReader& reader, const Grasping& g) {
  for (const auto& e : g.events) b.AddEvent(NsToSeconds(e.t_ns), e.kind, GraspEventLabel(e));
  for (const auto& gap : reader.Gaps()) {
    b.AddEvent(NsToSeconds(gap.t_start_ns), "gap",
               fmt::format("gap (device {}): {}", gap.device_id, gap.reason),
               NsToSeconds(gap.t_end_ns));
  }
  // Trial events of the fixtures sessions (chapter 6) as they are logged.
  for (const auto& e : reader.Events()) {
    if (e.kind.rfind("trial_", 0) == 0) b.AddEvent(NsToSeconds(e.t_ns), e.kind, e.kind);
  }
}

void AddTasks(DocumentBuilder& b, const scene::Scene& sc, const Grasping& g) {
  task::DemonstrationEvents demo{sc, g.events, g.poses};
  try {
    const auto r = task::RecogniseTasks(b.options().recognition, demo);
    for (const auto& t : r.tasks) {
      std::string label = fmt::format("{} {}", task::TaskTypeName(t.type), t.object);
      if (!t.target.empty()) label += " -> " + t.target;
      b.AddEvent(NsToSeconds(t.grasp_t_ns), "task", label, NsToSeconds(t.release_t_ns));
    }
    for (const auto& i : r.issues) b.AddEvent(NsToSeconds(i.t_ns), "issue", i.message);
    b.AddSummary(r.summary);
  } catch (const Error& e) {
    // The events cannot be read as tasks (for instance a grasp while another object is held):
    // the timeline shows the grasps, and the status bar why there are no tasks.
    b.AddSummary(fmt::format("no tasks: {}", e.what()));
  }
}

}  // namespace

namespace {

// What a session offers, each part optional: sessions imported from demonstrations have no
// glove, some have objects that are no valid scene. The parts that are there are drawn; why the
// others are not goes to the status bar. A scene given with --scene must be valid.
struct SessionParts {
  std::optional<scene::Scene> scene;
  std::optional<Eigen::Isometry3d> world_from_transmitter;
  std::vector<scene::HandFrame> frames;
  std::vector<std::string> notes;
};

SessionParts ReadParts(const session::SessionReader& reader, const ViewOptions& opt) {
  SessionParts p;
  try {
    p.scene = task::SessionScene(reader, opt.scene_path);
    (void)p.scene->Table();
  } catch (const Error& e) {
    if (!opt.scene_path.empty()) throw;
    p.scene.reset();
    p.notes.push_back(fmt::format("objects not drawn: {}", e.what()));
  }
  p.world_from_transmitter = reader.Transform("world", "transmitter");
  if (!p.world_from_transmitter) {
    p.notes.push_back("no world_from_transmitter frame: no hand or stations");
    return p;
  }
  try {
    p.frames = task::SessionHandFrames(reader, *p.world_from_transmitter, opt.hand);
  } catch (const Error& e) {
    p.notes.push_back(fmt::format("no virtual hand: {}", e.what()));
  }
  return p;
}

// Objects the session moves but whose shapes are not known (no valid scene): 3 cm boxes at
// their logged poses, so a demonstration still shows where the object went.
void AddUnshapedObjects(DocumentBuilder& b, const std::vector<session::ObjectPose>& poses,
                        const SessionParts& parts, std::map<std::string, std::string>* ids) {
  if (parts.scene) return;
  b.AddLayer("objects", "Objects");
  for (const auto& p : poses) {
    if (ids->count(p.object)) continue;
    Json node = {{"id", p.object},
                 {"layer", "objects"},
                 {"label", p.object},
                 {"shape", {{"type", "box"}, {"size_m", {0.03, 0.03, 0.03}}}},
                 {"color", "#8c8c8c"},
                 {"opacity", 0.7},
                 {"pose", PoseVector(p.world_from_object)},
                 {"info", {{"note", "shape unknown (no valid scene): drawn as a 3 cm box"}}}};
    (*ids)[p.object] = b.AddNode(std::move(node))["id"].get<std::string>();
  }
}

}  // namespace

void AddSession(DocumentBuilder& b, const std::string& path) {
  const ViewOptions& opt = b.options();
  const session::SessionReader reader(path);
  const SessionParts parts = ReadParts(reader, opt);
  const hand::HandModel model(opt.hand);
  const Grasping g =
      SessionGrasping(reader, parts.scene ? &*parts.scene : nullptr, model, parts.frames, opt);

  const std::string prefix = std::filesystem::path(path).stem().string();
  std::vector<double> clock_t;
  const auto kept = KeptFrames(parts.frames, opt.rate_hz, &clock_t);
  const std::string clock = clock_t.empty() ? "" : b.AddClock(prefix + "/hand", clock_t);
  std::map<std::string, std::string> ids;
  if (parts.scene)
    ids = b.AddSceneObjects(*parts.scene, opt.scene_path.empty() ? path : opt.scene_path);
  AddUnshapedObjects(b, g.poses, parts, &ids);
  if (!parts.frames.empty()) AddHand(b, model, parts.frames, kept, clock, g.contacts);
  AddObjectTracks(b, ids, g.poses, prefix);
  if (parts.world_from_transmitter) AddStations(b, reader, *parts.world_from_transmitter, prefix);
  AddTimeline(b, reader, g);
  std::string notes;
  for (const auto& n : parts.notes) notes += "; " + n;
  b.AddSummary(fmt::format("{}: {} hand frames ({} shown), {}{}", path, parts.frames.size(),
                           kept.size(), g.note, notes));
  if (parts.scene) AddTasks(b, *parts.scene, g);
}

}  // namespace pbdvr::viewer
