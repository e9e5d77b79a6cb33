// The live view of `capture --view`: the WebSocket /live of the viewer server (token, newest
// frame per client, acknowledgements), the live document, and the online virtual grasping of
// LiveState fed the samples of a session in capture-like batches, whose events must be exactly
// those of `pbdvr grasping` (RunVirtualGrasping over task::SessionHandFrames) on that session.

#include "pbdvr/viewer/live.h"

#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <functional>
#include <memory>
#include <set>
#include <thread>

#include "pbdvr/guidance/session_trials.h"
#include "pbdvr/session/session.h"
#include "pbdvr/task/demonstration.h"
#include "pbdvr/viewer/document_builder.h"
#include "pbdvr/viewer/server.h"
#include "test_data.h"

namespace pbdvr::viewer {
namespace {
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

struct Client {
  asio::io_context io;
  websocket::stream<tcp::socket> ws{io};
  // Connects to /live with `token`; false when the handshake is refused.
  bool Connect(int port, const std::string& token) {
    tcp::resolver resolver(io);
    asio::connect(ws.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
    beast::error_code ec;
    ws.handshake("127.0.0.1", "/live?token=" + token, ec);
    return !ec;
  }
  Json Read() {
    beast::flat_buffer b;
    ws.read(b);
    return Json::parse(beast::buffers_to_string(b.data()));
  }
};

Bundle TestBundle() { return {"<html><!--PBDVR_SCENE--></html>", "// js"}; }

bool WaitFor(const std::function<bool()>& ok) {
  for (int i = 0; i < 1000 && !ok(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return ok();
}

// A started server on a free loopback port with the token "tok", with or without /live.
std::unique_ptr<ViewerServer> StartServer(bool live) {
  ServerOptions o;
  o.token = "tok";
  o.live = live;
  auto server = std::make_unique<ViewerServer>(o, TestBundle(), Json::object());
  server->Start();
  return server;
}

TEST(LiveServer, RefusesAWrongTokenAndIsAbsentWithoutLive) {
  const auto live = StartServer(true);
  Client bad;
  EXPECT_FALSE(bad.Connect(live->port(), "nope"));
  Client good;
  EXPECT_TRUE(good.Connect(live->port(), "tok"));
  const auto view = StartServer(false);
  Client none;
  EXPECT_FALSE(none.Connect(view->port(), "tok"));
}

TEST(LiveServer, SendsEventsInOrderAndTheNewestFrameAndCountsAcks) {
  const auto owned = StartServer(true);
  ViewerServer& server = *owned;
  Client c;
  ASSERT_TRUE(c.Connect(server.port(), "tok"));
  ASSERT_TRUE(WaitFor([&] { return server.live_stats().clients == 1; }));
  // A client that connects and never reads (a stalled tab) must not hold the others back.
  Client stalled;
  ASSERT_TRUE(stalled.Connect(server.port(), "tok"));
  ASSERT_TRUE(WaitFor([&] { return server.live_stats().clients == 2; }));
  const std::string pad(20000, 'x');
  for (int k = 1; k <= 2000; ++k) {
    server.Broadcast(Json({{"type", "frame"}, {"seq", k}, {"pad", pad}}).dump(), true);
    if (k % 500 == 0) server.Broadcast(Json({{"type", "event"}, {"n", k}}).dump(), false);
  }
  int frames = 0, last_seq = 0;
  std::vector<int> events;
  while (last_seq < 2000) {
    const Json m = c.Read();
    if (m["type"] == "event") {
      events.push_back(m["n"].get<int>());
      continue;
    }
    ASSERT_GT(m["seq"].get<int>(), last_seq);  // newer each time, never a stale one
    last_seq = m["seq"].get<int>();
    ++frames;
  }
  EXPECT_EQ(events, (std::vector<int>{500, 1000, 1500, 2000}));
  EXPECT_LE(frames, 2000);
  c.ws.write(asio::buffer(
      Json({{"type", "ack"}, {"seq", 2000}, {"arrival_unix_ms", 1000.0}, {"drawn_unix_ms", 1012.5}})
          .dump()));
  c.ws.write(asio::buffer(std::string("{\"type\": \"record\", \"please\": true}")));
  ASSERT_TRUE(WaitFor([&] { return server.live_stats().acks == 1; }));
  EXPECT_DOUBLE_EQ(server.live_stats().Median(), 12.5);
  c.ws.close(websocket::close_code::normal);
  ASSERT_TRUE(WaitFor([&] { return server.live_stats().clients == 1; }));
}

// The samples of a session as the tap hands them over: batches of `batch_ms` in write order,
// the tracker's batch first or the glove's first.
std::vector<capture::TapBatch> Batches(const session::SessionReader& r, int64_t batch_ms,
                                       bool tracker_first) {
  const auto glove = r.GloveSamples();
  const auto tracker = r.TrackerSamples();
  std::vector<capture::TapBatch> out;
  size_t g = 0, t = 0;
  for (int64_t end = 0; g < glove.size() || t < tracker.size(); end += batch_ms * 1'000'000) {
    capture::TapBatch b;
    while (g < glove.size() && glove[g].t_ns < end) b.glove.push_back(glove[g++]);
    while (t < tracker.size() && tracker[t].t_ns < end) b.tracker.push_back(tracker[t++]);
    if (tracker_first && !b.tracker.empty()) {
      capture::TapBatch only_tracker;
      only_tracker.tracker = std::move(b.tracker);
      out.push_back(std::move(only_tracker));
      b.tracker.clear();
    }
    out.push_back(std::move(b));
  }
  return out;
}

TEST(LiveState, OnlineGraspingGivesTheOfflineEvents) {
  const std::string path = testing::Ch3Exp2Session();
  ASSERT_FALSE(path.empty());
  const session::SessionReader reader(path);
  LiveSetup setup;
  setup.scene = task::SessionScene(reader, "");
  setup.world_from_transmitter = task::SessionWorldFromTransmitter(reader);
  setup.stations = 2;
  const auto frames =
      task::SessionHandFrames(reader, setup.world_from_transmitter, setup.view.hand);
  const auto offline = scene::RunVirtualGrasping(setup.view.grasp, *setup.scene,
                                                 hand::HandModel(setup.view.hand), frames);
  ASSERT_GE(offline.grasps, 2) << offline.summary;
  for (const auto& [batch_ms, tracker_first] :
       std::vector<std::pair<int64_t, bool>>{{10, false}, {10, true}, {1, true}, {250, false}}) {
    LiveState live(setup);
    std::vector<Json> messages;
    int64_t seq = 0;
    std::optional<Json> last_frame;
    for (const auto& b : Batches(reader, batch_ms, tracker_first)) {
      for (auto& m : live.Add(b)) messages.push_back(std::move(m));
      if (auto f = live.Frame(++seq, 0)) last_frame = std::move(f);
    }
    for (auto& m : live.Finish()) messages.push_back(std::move(m));
    if (auto f = live.Frame(++seq, 0)) last_frame = std::move(f);  // the last hand frames
    EXPECT_FALSE(live.Frame(++seq, 0)) << "a frame without a new sample";
    EXPECT_EQ(live.hand_frames(), static_cast<int64_t>(frames.size()));
    const auto& online = live.events();
    ASSERT_EQ(online.size(), offline.events.size()) << batch_ms;
    ASSERT_EQ(messages.size(), online.size());
    for (size_t i = 0; i < online.size(); ++i) {
      EXPECT_EQ(online[i].t_ns, offline.events[i].t_ns) << i;
      EXPECT_EQ(online[i].kind, offline.events[i].kind) << i;
      EXPECT_EQ(online[i].object, offline.events[i].object) << i;
      EXPECT_EQ(messages[i]["type"], "event");
      EXPECT_EQ(messages[i]["kind"], online[i].kind);
      EXPECT_EQ(messages[i]["object"], online[i].object);
    }
    ASSERT_TRUE(last_frame);
    // The hand's segments are in every frame, at the hand model's pose of the last hand frame.
    const hand::HandModel model(setup.view.hand);
    const auto pose = model.Pose(frames.back().joints, frames.back().world_from_receiver);
    for (const auto& seg : pose.segments) {
      const auto want = PoseVector(HandSegmentNodePose(seg));
      const auto got = (*last_frame)["poses"]["hand/" + seg.name].get<std::vector<double>>();
      ASSERT_EQ(got.size(), 7u);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 1e-12) << seg.name;
    }
  }
}

// Independent reference of the fixture rule on a grasping result: each grasp..release of the
// peg is an attempt judged at its release pose; the aid is on at each pose in [grasp, release]
// inside the zone, by brute force over the poses.
struct ReferenceTrials {
  std::vector<guidance::FixtureAttempt> attempts;
  std::vector<std::pair<int64_t, std::string>> switches;  // fixture_on / fixture_off
};
ReferenceTrials Reference(const guidance::FixtureTask& task, const scene::GraspingResult& r) {
  ReferenceTrials out;
  std::vector<std::pair<int64_t, int64_t>> held;
  for (const auto& e : r.events) {
    if (e.object != task.peg) continue;
    if (e.kind == "grasp") held.push_back({e.t_ns, -1});
    if (e.kind == "release") held.back().second = e.t_ns;
  }
  for (const auto& [g, rel] : held) {
    bool on = false;
    Eigen::Vector3d last = Eigen::Vector3d::Zero();
    for (const auto& p : r.poses) {
      if (p.object != task.peg || p.t_ns < g || p.t_ns > rel) continue;
      last = p.world_from_object.translation();
      const double d = (last - task.container_centre_m).head<2>().norm();
      const bool inside =
          d < task.geometry.alpha * (task.geometry.hole_radius_m - task.geometry.peg_radius_m);
      if (inside != on && task.fixture != "none")
        out.switches.push_back({p.t_ns, inside ? "fixture_on" : "fixture_off"});
      if (task.fixture != "none") on = inside;
    }
    if (on) out.switches.push_back({rel, "fixture_off"});
    guidance::FixtureAttempt a;
    a.number = static_cast<int>(out.attempts.size()) + 1;
    a.grasp_t_ns = g;
    a.release_t_ns = rel;
    a.time_s = (rel - g) * 1e-9;
    a.distance_m = (last - task.container_centre_m).head<2>().norm();
    a.success = a.distance_m < task.geometry.Tolerance();
    out.attempts.push_back(a);
  }
  return out;
}

// `capture --fixtures` (LiveState with setup.fixtures and record) fed a ch6-devices session in
// several batch splits: the rows it hands to the capture are exactly the offline ones (virtual
// grasping over the file's hand frames, then FixtureEvents), which follow the brute-force
// reference, and `fixtures trials` on the session (whose events ch6-devices computed offline)
// finds the reference's attempts.
TEST(LiveState, FixtureTrialsOnlineAreTheOfflineOnes) {
  const std::string path = testing::Ch6DevicesSession();
  ASSERT_FALSE(path.empty());
  const session::SessionReader reader(path);
  LiveSetup setup;
  setup.scene = task::SessionScene(reader, "");
  setup.world_from_transmitter = task::SessionWorldFromTransmitter(reader);
  setup.view.grasp.return_after_release_s = 1.0;  // as capture --fixtures
  setup.fixtures = guidance::FixtureTaskOptions{};
  setup.fixtures->fixture = "color";
  for (const auto& e : reader.Events()) {
    if (e.kind == "trial_start")
      setup.fixtures->fixture = Json::parse(e.data_json)["fixture"].get<std::string>();
  }
  setup.record = true;
  const auto task = LiveFixtureTask(setup);
  const auto frames =
      task::SessionHandFrames(reader, setup.world_from_transmitter, setup.view.hand);
  const auto offline = scene::RunVirtualGrasping(setup.view.grasp, *setup.scene,
                                                 hand::HandModel(setup.view.hand), frames);
  const auto trial_events = guidance::FixtureEvents(task, 0, offline.events, offline.poses);
  const ReferenceTrials ref = Reference(task, offline);
  ASSERT_EQ(ref.attempts.size(), 2u) << offline.summary;

  // The offline trial events are the reference's switches after one trial_start.
  ASSERT_EQ(trial_events.size(), ref.switches.size() + 1);
  EXPECT_EQ(trial_events[0].kind, "trial_start");
  for (size_t i = 0; i < ref.switches.size(); ++i) {
    EXPECT_EQ(trial_events[i + 1].t_ns, ref.switches[i].first) << i;
    EXPECT_EQ(trial_events[i + 1].kind, ref.switches[i].second) << i;
  }
  const auto key = [](const session::Event& e) {
    return std::make_tuple(e.t_ns, e.kind, e.object);
  };
  std::multiset<std::tuple<int64_t, std::string, std::string>> want_events;
  for (const auto& e : offline.events) want_events.insert(key(e));
  for (const auto& e : trial_events) want_events.insert(key(e));

  for (const auto& [batch_ms, tracker_first] :
       std::vector<std::pair<int64_t, bool>>{{10, false}, {10, true}, {1, true}, {250, false}}) {
    LiveState live(setup);
    capture::DerivedRows rows;
    int feedback_on = 0, attempts_sent = 0;
    const auto take = [&](const std::vector<Json>& messages) {
      for (const auto& m : messages) {
        if (m["type"] == "feedback" && m["in_zone"] == true) ++feedback_on;
        if (m["type"] == "event" && m["kind"].get<std::string>().rfind("trial_", 0) == 0 &&
            m["kind"] != "trial_start")
          ++attempts_sent;
      }
      auto d = live.TakeDerived();
      rows.events.insert(rows.events.end(), d.events.begin(), d.events.end());
      rows.poses.insert(rows.poses.end(), d.poses.begin(), d.poses.end());
    };
    for (const auto& b : Batches(reader, batch_ms, tracker_first)) take(live.Add(b));
    take(live.Finish());
    std::multiset<std::tuple<int64_t, std::string, std::string>> got_events;
    for (const auto& e : rows.events) got_events.insert(key(e));
    EXPECT_EQ(got_events, want_events) << batch_ms;
    ASSERT_EQ(rows.poses.size(), offline.poses.size()) << batch_ms;
    for (size_t i = 0; i < rows.poses.size(); ++i) {
      EXPECT_EQ(rows.poses[i].t_ns, offline.poses[i].t_ns) << i;
      EXPECT_EQ(rows.poses[i].object, offline.poses[i].object) << i;
      EXPECT_EQ(rows.poses[i].world_from_object.matrix(),
                offline.poses[i].world_from_object.matrix())
          << i;
    }
    const auto& attempts = live.fixtures()->attempts();
    ASSERT_EQ(attempts.size(), ref.attempts.size()) << batch_ms;
    for (size_t i = 0; i < attempts.size(); ++i) {
      EXPECT_EQ(attempts[i].success, ref.attempts[i].success) << i;
      EXPECT_EQ(attempts[i].grasp_t_ns, ref.attempts[i].grasp_t_ns) << i;
      EXPECT_EQ(attempts[i].release_t_ns, ref.attempts[i].release_t_ns) << i;
    }
    EXPECT_EQ(attempts_sent, static_cast<int>(attempts.size()));
    int ons = 0;
    for (const auto& sw : ref.switches) ons += sw.second == "fixture_on";
    EXPECT_EQ(feedback_on, ons);
  }

  // The session's events (ch6-devices ran the same offline rule) read by `fixtures trials`.
  const auto trials = guidance::TrialsFromSession({}, path);
  ASSERT_EQ(trials.trials.size(), ref.attempts.size());
  for (size_t i = 0; i < trials.trials.size(); ++i) {
    EXPECT_EQ(trials.trials[i].success, ref.attempts[i].success) << i;
    EXPECT_NEAR(trials.trials[i].time_s, ref.attempts[i].time_s, 1e-9) << i;
    EXPECT_EQ(trials.trials[i].fixture, task.fixture);
  }
}

// The live document of --fixtures draws the acceptability zone (radius R_a at the container).
TEST(LiveState, TheFixturesDocumentHasTheAcceptabilityZone) {
  LiveSetup setup;
  setup.scene = scene::ReadScene(PBDVR_SOURCE_DIR "/datasets/scenes/ch6-peg-in-hole.json");
  setup.fixtures = guidance::FixtureTaskOptions{};
  setup.fixtures->fixture = "sound";
  const Json doc = LiveSceneDocument(setup, "tok");
  ASSERT_TRUE(doc["live"].contains("fixtures"));
  EXPECT_EQ(doc["live"]["fixtures"]["peg"], "peg");
  const auto& box = setup.scene->Require("container", "test");
  bool zone = false;
  for (const auto& n : doc["nodes"]) {
    if (n["id"] != doc["live"]["fixtures"]["zone"]) continue;
    zone = true;
    EXPECT_NEAR(n["shape"]["radius_m"].get<double>(), box.hole_radius_m, 1e-12);  // alpha 1
    EXPECT_NEAR(n["pose"][0].get<double>(), box.world_from_object.translation().x(), 1e-12);
  }
  EXPECT_TRUE(zone);
  setup.fixtures->peg_object = "container";
  EXPECT_THROW(LiveSceneDocument(setup, "tok"), Error);  // not a cylinder
}

TEST(LiveState, TheCameraFollowsTheHeadStation) {
  LiveSetup setup;
  setup.stations = 2;
  setup.head_station = 2;
  setup.world_from_transmitter.translation() = Eigen::Vector3d(0, 0, 1);
  LiveState live(setup);
  capture::TapBatch b;
  for (int k = 0; k < 3; ++k) {
    for (int station : {1, 2}) {
      session::TrackerSample s;
      s.t_ns = k * 8'333'333 + station;
      s.station = station;
      s.position_m = Eigen::Vector3d(0.1 * station, 0.01 * k, 0.2);
      b.tracker.push_back(s);
    }
  }
  live.Add(b);
  const auto frame = live.Frame(1, 0);
  ASSERT_TRUE(frame);
  ASSERT_TRUE(frame->contains("camera"));
  const auto camera = (*frame)["camera"].get<std::vector<double>>();
  ASSERT_EQ(camera.size(), 7u);
  EXPECT_NEAR(camera[0], 0.2, 1e-12);
  EXPECT_NEAR(camera[1], 0.02, 1e-12);
  EXPECT_NEAR(camera[2], 1.2, 1e-12);  // in the world: the registration applied
  EXPECT_EQ((*frame)["poses"]["stations/2"].get<std::vector<double>>(), camera);
  setup.head_station = 0;
  LiveState no_head(setup);
  no_head.Add(b);
  EXPECT_FALSE(no_head.Frame(1, 0)->contains("camera"));
}

TEST(LiveState, TheDocumentHasTheObjectsTheHandAndTheStations) {
  const std::string path = testing::Ch3Exp2Session();
  ASSERT_FALSE(path.empty());
  const session::SessionReader reader(path);
  LiveSetup setup;
  setup.scene = task::SessionScene(reader, "");
  setup.stations = 2;
  setup.head_station = 2;
  const Json doc = LiveSceneDocument(setup, "tok");
  EXPECT_EQ(doc["live"]["websocket_url"], "live");
  EXPECT_EQ(doc["live"]["token"], "tok");
  std::set<std::string> ids;
  for (const auto& n : doc["nodes"]) ids.insert(n["id"].get<std::string>());
  for (const auto& o : setup.scene->objects) EXPECT_TRUE(ids.count(o.name)) << o.name;
  const auto rest = hand::HandModel(setup.view.hand).Pose(hand::HandJoints{}, {});
  for (const auto& s : rest.segments) EXPECT_TRUE(ids.count("hand/" + s.name)) << s.name;
  EXPECT_TRUE(ids.count("stations/1") && ids.count("stations/2"));
}

}  // namespace
}  // namespace pbdvr::viewer
