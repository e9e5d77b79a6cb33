#include "pbdvr/viewer/live.h"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/time.h"
#include "pbdvr/hand/hand_model.h"
#include "pbdvr/viewer/document_builder.h"

namespace pbdvr::viewer {
namespace {

constexpr const char* kContactColor = "#ffd700";
constexpr const char* kZoneColor = "#00c853";  // the peg inside the acceptability zone
constexpr double kToneHz = 1000.0;             // the sound aid of thesis 6.3.1
constexpr const char* kZoneNode = "fixtures/zone";
// A glove silent for this long (an outage): hand frames are made with its newest sample.
constexpr int64_t kGloveWaitNs = 500'000'000;

std::string StationId(int station) { return fmt::format("stations/{}", station); }

double Ms(int64_t ns) { return static_cast<double>(ns) * 1e-6; }

int64_t UnixNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Json EventMessage(const session::Event& e) {
  return {{"type", "event"},
          {"t_s", NsToSeconds(e.t_ns)},
          {"kind", e.kind},
          {"object", e.object},
          {"label", GraspEventLabel(e)}};
}

const scene::SceneObject& PickLive(const scene::Scene& scene, const std::string& name,
                                   scene::Role role, const char* what) {
  if (!name.empty()) return scene.Require(name, "--fixtures");
  const scene::SceneObject* found = nullptr;
  for (const auto& o : scene.objects) {
    if (o.role != role) continue;
    if (found) Fail("--fixtures: the scene has several {} objects: name the {}", what, what);
    found = &o;
  }
  if (!found) Fail("--fixtures: the scene has no {} object", what);
  return *found;
}

}  // namespace

guidance::FixtureTask LiveFixtureTask(const LiveSetup& setup) {
  if (!setup.fixtures) Fail("no fixture task");
  if (!setup.scene) Fail("--fixtures needs --scene (the peg and the container)");
  const auto& peg =
      PickLive(*setup.scene, setup.fixtures->peg_object, scene::Role::kGraspable, "graspable");
  const auto& box = PickLive(*setup.scene, setup.fixtures->container_object,
                             scene::Role::kContainer, "container");
  if (peg.shape != scene::Shape::kCylinder)
    Fail("--fixtures: the peg '{}' is not a cylinder", peg.name);
  if (box.shape != scene::Shape::kContainer) Fail("--fixtures: '{}' is not a container", box.name);
  return guidance::MakeFixtureTask(*setup.fixtures, peg.name, box.world_from_object.translation(),
                                   peg.size_m.x(), box.hole_radius_m);
}

Json LiveSceneDocument(const LiveSetup& setup, const std::string& token) {
  DocumentBuilder b(setup.view);
  if (setup.scene) b.AddSceneObjects(*setup.scene, setup.scene_source);
  const hand::HandModel model(setup.view.hand);
  b.AddLayer("hand", "Virtual hand");
  const hand::HandPose rest = model.Pose(hand::HandJoints{}, setup.world_from_transmitter);
  for (const auto& seg : rest.segments) {
    b.AddNode({{"id", "hand/" + seg.name},
               {"layer", "hand"},
               {"label", seg.name},
               {"shape", HandSegmentShape(seg)},
               {"color", "#e8b894"},
               {"pose", PoseVector(HandSegmentNodePose(seg))},
               {"info", {{"part", seg.name}, {"length_m", seg.length_m}}}});
  }
  b.AddLegend("contact on a phalanx", kContactColor);
  b.AddLayer("stations", "Tracker stations");
  for (int k = 1; k <= setup.stations; ++k) {
    b.AddNode({{"id", StationId(k)},
               {"layer", "stations"},
               {"label", fmt::format("station {}", k)},
               {"shape", {{"type", "sphere"}, {"radius_m", 0.008}}},
               {"color", PaletteColor(static_cast<size_t>(k))},
               {"pose", PoseVector(setup.world_from_transmitter)},
               {"info", {{"station", k}, {"head", k == setup.head_station}}}});
  }
  std::optional<guidance::FixtureTask> task;
  if (setup.fixtures) {
    task = LiveFixtureTask(setup);
    // The acceptability zone: a thin disc of radius R_a at the container's rim (thesis fig.
    // 6.3's dashed circle); the peg's centre inside alpha (R_h - r) of O is a success.
    const auto& box = PickLive(*setup.scene, setup.fixtures->container_object,
                               scene::Role::kContainer, "container");
    b.AddLayer("fixtures", "Virtual fixtures");
    Eigen::Isometry3d zone = Eigen::Isometry3d::Identity();
    zone.translation() = task->container_centre_m;
    zone.translation().z() += 0.5 * box.size_m.z() + 0.002;
    b.AddNode({{"id", kZoneNode},
               {"layer", "fixtures"},
               {"label", "acceptability zone"},
               {"shape",
                {{"type", "cylinder"},
                 {"radius_m", task->geometry.AcceptanceRadius()},
                 {"length_m", 0.002}}},
               {"color", kZoneColor},
               {"opacity", 0.35},
               {"pose", PoseVector(zone)},
               {"info",
                {{"fixture", task->fixture},
                 {"experiment", task->experiment},
                 {"alpha", task->geometry.alpha},
                 {"hole_radius_m", task->geometry.hole_radius_m},
                 {"acceptance_radius_m", task->geometry.AcceptanceRadius()},
                 {"tolerance_m", task->geometry.Tolerance()}}}});
    b.AddLegend("peg inside the acceptability zone", kZoneColor);
  }
  b.AddSummary(fmt::format(
      "live capture: {} objects, {} stations{}", setup.scene ? setup.scene->objects.size() : 0,
      setup.stations,
      setup.head_station > 0 ? fmt::format(", camera on station {}", setup.head_station) : ""));
  Json doc = b.Finish("live capture");
  doc["live"] = {{"websocket_url", "live"},
                 {"token", token},
                 {"frame_rate_hz", setup.frame_rate_hz},
                 {"head_station", setup.head_station}};
  if (task) {
    doc["live"]["fixtures"] = {{"peg", task->peg},
                               {"zone", kZoneNode},
                               {"fixture", task->fixture},
                               {"color", kZoneColor},
                               {"tone_hz", kToneHz}};
  }
  return doc;
}

LiveState::LiveState(const LiveSetup& setup) : setup_(setup), model_(setup.view.hand) {
  if (setup_.scene) {
    grasping_ =
        std::make_unique<scene::IncrementalGrasping>(setup_.view.grasp, *setup_.scene, model_);
    for (const auto& o : setup_.scene->objects) object_ids_[o.name] = o.name;
  }
  if (setup_.fixtures) {
    monitor_ = std::make_unique<guidance::FixtureMonitor>(LiveFixtureTask(setup_), 0);
  }
}

capture::DerivedRows LiveState::TakeDerived() {
  capture::DerivedRows out;
  std::swap(out, derived_);
  return out;
}

// The rows virtual grasping has settled since the last call: to the fixture monitor, to the
// session (setup.record) and, as feedback and trial events, to the page.
void LiveState::Settle(std::vector<Json>* messages) {
  const auto& all = grasping_->events();
  std::vector<session::Event> events(all.begin() + static_cast<std::ptrdiff_t>(events_settled_),
                                     all.end());
  events_settled_ = all.size();
  std::vector<session::ObjectPose> poses = grasping_->SettledPoses(poses_settled_);
  poses_settled_ += poses.size();
  if (monitor_) monitor_->Add(events, poses);
  if (setup_.record) {
    derived_.events.insert(derived_.events.end(), events.begin(), events.end());
    derived_.poses.insert(derived_.poses.end(), poses.begin(), poses.end());
  }
  if (!monitor_) return;
  const auto& fe = monitor_->events();
  for (; fixture_events_ < fe.size(); ++fixture_events_) {
    if (setup_.record) derived_.events.push_back(fe[fixture_events_]);
    if (fe[fixture_events_].kind != "trial_start") continue;
    Json m = EventMessage(fe[fixture_events_]);
    m["label"] = "trial_start " + monitor_->task().fixture;
    messages->push_back(std::move(m));
  }
  const std::string fixture = monitor_->task().fixture;
  if (monitor_->in_zone() != zone_sent_) {
    zone_sent_ = monitor_->in_zone();
    Json f = {{"type", "feedback"},
              {"node", monitor_->task().peg},
              {"in_zone", zone_sent_},
              {"fixture", fixture}};
    f["color"] =
        zone_sent_ && fixture.find("color") != std::string::npos ? Json(kZoneColor) : Json(nullptr);
    if (zone_sent_ && fixture.find("sound") != std::string::npos) {
      f["tone_hz"] = kToneHz;
      f["duration_s"] = 0.15;
    }
    messages->push_back(std::move(f));
  }
  const auto& attempts = monitor_->attempts();
  for (; attempts_sent_ < attempts.size(); ++attempts_sent_) {
    const auto& a = attempts[attempts_sent_];
    messages->push_back({{"type", "event"},
                         {"t_s", NsToSeconds(a.release_t_ns)},
                         {"kind", a.success ? "trial_success" : "trial_error"},
                         {"object", monitor_->task().peg},
                         {"attempt", a.number},
                         {"time_s", a.time_s},
                         {"distance_m", a.distance_m},
                         {"label", fmt::format("attempt {}: {} in {:.2f} s ({:.1f} mm from the "
                                               "centre)",
                                               a.number, a.success ? "success" : "error", a.time_s,
                                               a.distance_m * 1e3)}});
  }
}

LiveState::~LiveState() = default;

const std::vector<session::Event>& LiveState::events() const {
  static const std::vector<session::Event> none;
  return grasping_ ? grasping_->events() : none;
}

void LiveState::MakeHandFrame(const session::TrackerSample& s, const session::GloveSample& g,
                              std::vector<Json>* events) {
  scene::HandFrame f;
  f.t_ns = s.t_ns;
  f.world_from_receiver = setup_.world_from_transmitter * s.transmitter_from_receiver();
  try {
    f.joints = hand::JointsFromGlove(g.angles_rad, setup_.view.hand, "live glove sample");
  } catch (const Error&) {
    return;  // angles that are no hand (as `pbdvr grasping` refuses them): no frame
  }
  ++hand_frames_;
  dirty_ = true;
  if (grasping_) {
    hand_ = grasping_->Add(f);
    contact_parts_.clear();
    for (const auto& c : grasping_->contacts()) {
      if (c.distance_m <= setup_.view.grasp.grasp_epsilon_m) contact_parts_.insert(c.hand_part);
    }
    const auto& all = grasping_->events();
    for (; events_sent_ < all.size(); ++events_sent_)
      events->push_back(EventMessage(all[events_sent_]));
    Settle(events);
  } else {
    hand_ = model_.Pose(f.joints, f.world_from_receiver);
  }
}

// Hand frames as task::SessionHandFrames makes them from the file: each hand-station sample
// with the newest glove sample at or before it (the first glove sample for earlier ones), so a
// tracker sample waits until a later glove sample has come (or the capture ends).
void LiveState::Drain(bool final, std::vector<Json>* events) {
  while (!waiting_.empty()) {
    const auto& s = waiting_.front();
    if (!glove_) {
      if (gloves_.empty()) {
        if (!final) return;
        waiting_.clear();  // no glove at all: no hand
        return;
      }
      glove_ = gloves_.front();
      gloves_.pop_front();
    }
    while (!gloves_.empty() && gloves_.front().t_ns <= s.t_ns) {
      glove_ = gloves_.front();
      gloves_.pop_front();
    }
    const bool decided = !gloves_.empty() || final || newest_t_ns_ - s.t_ns > kGloveWaitNs;
    if (!decided) return;
    MakeHandFrame(s, *glove_, events);
    waiting_.pop_front();
  }
}

std::vector<Json> LiveState::Add(const capture::TapBatch& batch) {
  std::vector<Json> events;
  for (const auto& g : batch.glove) {
    gloves_.push_back(g);
    newest_t_ns_ = std::max(newest_t_ns_, g.t_ns);
  }
  for (const auto& s : batch.tracker) {
    if (!s.position_m.allFinite() || !s.orientation.coeffs().allFinite()) continue;
    newest_t_ns_ = std::max(newest_t_ns_, s.t_ns);
    stations_[s.station] = setup_.world_from_transmitter * s.transmitter_from_receiver();
    dirty_ = true;
    if (!hand_station_ || s.station < *hand_station_) hand_station_ = s.station;
    if (s.station == *hand_station_) waiting_.push_back(s);
  }
  Drain(false, &events);
  return events;
}

std::vector<Json> LiveState::Finish() {
  std::vector<Json> events;
  Drain(true, &events);
  if (grasping_) {
    grasping_->Finish();
    const auto& all = grasping_->events();
    for (; events_sent_ < all.size(); ++events_sent_)
      events.push_back(EventMessage(all[events_sent_]));
    Settle(&events);
  }
  return events;
}

std::optional<Json> LiveState::Frame(int64_t seq, int64_t session_start_unix_ns) {
  if (!dirty_) return std::nullopt;
  dirty_ = false;
  Json poses = Json::object();
  Json highlights = Json::object();
  if (hand_) {
    for (const auto& seg : hand_->segments) {
      poses["hand/" + seg.name] = PoseVector(HandSegmentNodePose(seg));
    }
  }
  for (const auto& [station, pose] : stations_) poses[StationId(station)] = PoseVector(pose);
  if (grasping_) {
    for (const auto& [name, pose] : grasping_->poses()) {
      const auto it = object_ids_.find(name);
      if (it == object_ids_.end()) continue;
      std::vector<double> v = PoseVector(pose);
      auto& sent = sent_objects_[name];
      if (sent == v) continue;
      sent = v;
      poses[it->second] = std::move(v);
    }
    for (const auto& part : contact_parts_) {
      if (!drawn_contacts_.count(part)) highlights["hand/" + part] = kContactColor;
    }
    for (const auto& part : drawn_contacts_) {
      if (!contact_parts_.count(part)) highlights["hand/" + part] = nullptr;
    }
    drawn_contacts_ = contact_parts_;
  }
  Json frame = {{"type", "frame"},
                {"seq", seq},
                {"t_s", NsToSeconds(newest_t_ns_)},
                {"arrival_unix_ms", std::round(Ms(session_start_unix_ns + newest_t_ns_))},
                {"poses", std::move(poses)},
                {"highlights", std::move(highlights)}};
  if (setup_.head_station > 0) {
    if (const auto it = stations_.find(setup_.head_station); it != stations_.end()) {
      frame["camera"] = PoseVector(it->second);
    }
  }
  return frame;
}

// ---- the viewer thread

LiveView::LiveView(LiveSetup setup, capture::SampleTap* tap, Send send,
                   std::function<void(Json&)> extra_status)
    : setup_(std::move(setup)),
      tap_(tap),
      send_(std::move(send)),
      extra_status_(std::move(extra_status)),
      state_(std::make_unique<LiveState>(setup_)) {
  if (const std::string why = setup_.Check(); !why.empty()) throw Error(why);
}

std::string LiveSetup::Check() const {
  if (!(frame_rate_hz > 0 && frame_rate_hz <= 1000))
    return "live frame rate must be in (0, 1000] Hz";
  return {};
}

LiveView::~LiveView() { Stop(); }

void LiveView::Start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { Loop(); });
}

void LiveView::Stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
}

std::vector<session::Event> LiveView::events() const {
  const std::lock_guard lock(mutex_);
  return state_->events();
}

std::vector<double> LiveView::send_latency_ms() const {
  const std::lock_guard lock(mutex_);
  return send_latency_ms_;
}

void LiveView::Pass(bool final) {
  capture::TapBatch batch = tap_->Take();
  std::vector<Json> events;
  std::optional<Json> frame;
  {
    const std::lock_guard lock(mutex_);
    events = state_->Add(batch);
    if (final) {
      auto last = state_->Finish();
      events.insert(events.end(), last.begin(), last.end());
    }
    if (setup_.record) tap_->PostDerived(state_->TakeDerived());
    frame = state_->Frame(frames_sent_ + 1, tap_->session_start_unix_ns());
  }
  for (const auto& e : events) send_(e.dump(), false);
  const int64_t now = UnixNs();
  if (frame) {
    send_(frame->dump(), true);
    ++frames_sent_;
    const std::lock_guard lock(mutex_);
    if (send_latency_ms_.size() < 1'000'000)
      send_latency_ms_.push_back(Ms(now) - (*frame)["arrival_unix_ms"].get<double>());
  }
  if (batch.status &&
      (final || now - last_status_ns_ >= static_cast<int64_t>(setup_.status_interval_s * 1e9))) {
    last_status_ns_ = now;
    const capture::CaptureStatus& st = *batch.status;
    Json rates = Json::object();
    for (const auto& d : st.devices) rates[d.name] = d.rate_hz;
    Json status = {
        {"type", "status"},
        {"text", fmt::format("{} {:.1f} s", final ? "stopped at" : "recording", st.elapsed_s)},
        {"elapsed_s", st.elapsed_s},
        {"rates_hz", rates},
        {"gaps", st.gaps},
        {"file_bytes", st.file_bytes},
        {"viewer_dropped_samples", tap_->dropped()},
        {"hand_frames", state_->hand_frames()}};
    if (extra_status_) extra_status_(status);
    send_(status.dump(), false);
  }
}

void LiveView::Loop() {
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / setup_.frame_rate_hz));
  auto next = std::chrono::steady_clock::now();
  while (running_) {
    Pass(false);
    next += period;
    const auto now = std::chrono::steady_clock::now();
    if (next < now) next = now;  // behind: no burst of frames to catch up
    std::this_thread::sleep_until(next);
  }
  Pass(true);
}

}  // namespace pbdvr::viewer
