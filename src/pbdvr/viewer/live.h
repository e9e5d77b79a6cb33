#pragma once
// The live view of `pbdvr capture --view` (issue 13, thesis ch. 2: the demonstration
// environment): the page of `pbdvr view` fed over the server's WebSocket while the session
// records. The capture hands its samples to a capture::SampleTap (it never waits on the
// viewer); a viewer thread turns them into hand frames exactly as `pbdvr grasping` builds them
// from the file (each tracker sample of the hand station with the newest glove sample at or
// before it), runs the same virtual grasping one frame at a time, and sends at most
// frame_rate_hz `frame` messages (hand segment poses by the hand model's forward kinematics,
// the objects, the stations, contacts as highlights, the head camera), each grasp and release
// as an `event`, and a `status` every status_interval_s. Message format: datasets/README.md,
// "Viewer scene documents", "Live messages".

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "pbdvr/capture/capture.h"
#include "pbdvr/core/json.h"
#include "pbdvr/guidance/fixture_monitor.h"
#include "pbdvr/scene/grasping.h"
#include "pbdvr/viewer/scene_document.h"

namespace pbdvr::viewer {

struct LiveSetup {
  ViewOptions view;                   // hand and grasp options (as `pbdvr grasping` takes them)
  std::optional<scene::Scene> scene;  // objects to draw and grasp (capture --scene)
  std::string scene_source;           // its path, for the document
  Eigen::Isometry3d world_from_transmitter = Eigen::Isometry3d::Identity();
  int stations = 1;      // tracker stations recorded (1..4); the hand is on the lowest seen
  int head_station = 0;  // 0: none; else the camera follows this station
  double frame_rate_hz = 60.0;
  double status_interval_s = 1.0;
  // `capture --fixtures`: the peg-in-hole task of thesis ch. 6 runs on the scene (needs one),
  // and the grasping events, object poses and trial events go to the session (record).
  std::optional<guidance::FixtureTaskOptions> fixtures;
  bool record = false;  // hand the derived rows to the capture (SampleTap::PostDerived)

  // Empty when valid (frame_rate_hz in (0, 1000]), else the one-line problem.
  std::string Check() const;
};

// The peg-in-hole task of `setup.fixtures` on the scene: the peg and container resolved (by
// name, else the only graspable object and the only container). Throws pbdvr::Error.
guidance::FixtureTask LiveFixtureTask(const LiveSetup& setup);

// The document the page opens first: the scene's objects, the hand's segments (at rest until
// the first frame), one node per station, and live: {websocket_url: "live", token}.
Json LiveSceneDocument(const LiveSetup& setup, const std::string& token);

// What the viewer thread computes from the tapped samples (no thread, no clock: tests drive it).
class LiveState {
 public:
  explicit LiveState(const LiveSetup& setup);
  ~LiveState();
  // The next tapped samples (in the order the capture wrote them); returns the grasp and
  // release `event` messages decided meanwhile.
  std::vector<Json> Add(const capture::TapBatch& batch);
  // End of the capture: hand frames still waiting for a later glove sample are made with the
  // newest one, and a release being confirmed happens. Returns the last events.
  std::vector<Json> Finish();
  // The newest frame (poses of the hand segments, objects and stations that changed since the
  // last one, contact highlights, camera), or nothing when no new sample came.
  std::optional<Json> Frame(int64_t seq, int64_t session_start_unix_ns);
  const std::vector<session::Event>& events() const;  // every grasp / release so far
  int64_t hand_frames() const { return hand_frames_; }
  // Rows for the session decided since the last call (grasping events and settled poses,
  // trial events), in the order `pbdvr grasping` and the fixture monitor find them.
  capture::DerivedRows TakeDerived();
  const guidance::FixtureMonitor* fixtures() const { return monitor_.get(); }

 private:
  void MakeHandFrame(const session::TrackerSample& s, const session::GloveSample& g,
                     std::vector<Json>* events);
  void Drain(bool final, std::vector<Json>* events);
  void Settle(std::vector<Json>* messages);
  LiveSetup setup_;
  hand::HandModel model_;
  std::unique_ptr<scene::IncrementalGrasping> grasping_;
  std::map<std::string, std::string> object_ids_;
  std::deque<session::TrackerSample> waiting_;  // hand-station samples waiting for the glove
  std::optional<session::GloveSample> glove_, next_glove_;
  std::deque<session::GloveSample> gloves_;  // glove samples not yet passed
  std::optional<int> hand_station_;
  std::map<int, Eigen::Isometry3d> stations_;
  std::optional<hand::HandPose> hand_;
  std::set<std::string> contact_parts_, drawn_contacts_;
  std::map<std::string, std::vector<double>> sent_objects_;
  size_t events_sent_ = 0;
  int64_t hand_frames_ = 0;
  int64_t newest_t_ns_ = -1;
  bool dirty_ = false;  // something to draw since the last frame
  std::unique_ptr<guidance::FixtureMonitor> monitor_;
  size_t events_settled_ = 0, poses_settled_ = 0, fixture_events_ = 0, attempts_sent_ = 0;
  bool zone_sent_ = false;
  capture::DerivedRows derived_;
};

// The viewer thread: takes from the tap, sends frames (at most frame_rate_hz), events and
// status through `send(message, is_frame)` (the server keeps only the newest frame per client).
class LiveView {
 public:
  using Send = std::function<void(const std::string& message, bool is_frame)>;
  // extra_status (optional) adds fields to each status message (the server's latency).
  LiveView(LiveSetup setup, capture::SampleTap* tap, Send send,
           std::function<void(Json&)> extra_status = {});
  ~LiveView();
  void Start();
  // Stops the thread after a last pass (Finish: the last events are sent).
  void Stop();
  int64_t frames_sent() const { return frames_sent_; }
  // Per frame sent: ms from the arrival of its newest sample to its hand-over to the server
  // (the capture's drain, the tap and this thread; the page's part comes from its acks).
  std::vector<double> send_latency_ms() const;
  std::vector<session::Event> events() const;
  // The peg-in-hole task (setup.fixtures) or null; read it after Stop().
  const guidance::FixtureMonitor* fixture_monitor() const { return state_->fixtures(); }

 private:
  void Loop();
  void Pass(bool final);
  LiveSetup setup_;
  capture::SampleTap* tap_;
  Send send_;
  std::function<void(Json&)> extra_status_;
  std::unique_ptr<LiveState> state_;
  mutable std::mutex mutex_;  // state_ between the thread and events()
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<int64_t> frames_sent_{0};
  int64_t last_status_ns_ = 0;
  std::vector<double> send_latency_ms_;  // under mutex_
};

}  // namespace pbdvr::viewer
