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
#include <set>
#include <thread>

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

TEST(LiveServer, RefusesAWrongTokenAndIsAbsentWithoutLive) {
  ServerOptions o;
  o.token = "tok";
  o.live = true;
  ViewerServer server(o, TestBundle(), Json::object());
  server.Start();
  Client bad;
  EXPECT_FALSE(bad.Connect(server.port(), "nope"));
  Client good;
  EXPECT_TRUE(good.Connect(server.port(), "tok"));
  ServerOptions plain;
  plain.token = "tok";
  ViewerServer view(plain, TestBundle(), Json::object());
  view.Start();
  Client none;
  EXPECT_FALSE(none.Connect(view.port(), "tok"));
}

TEST(LiveServer, SendsEventsInOrderAndTheNewestFrameAndCountsAcks) {
  ServerOptions o;
  o.token = "tok";
  o.live = true;
  ViewerServer server(o, TestBundle(), Json::object());
  server.Start();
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
