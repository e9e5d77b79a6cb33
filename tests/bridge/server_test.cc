// The simulated robot server in process, driven through the protocol by BridgeClient.
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "pbdvr/bridge/execute.h"
#include "pbdvr/bridge/protocol.h"
#include "pbdvr/bridge/robot_server.h"
#include "pbdvr/core/error.h"

namespace pbdvr::bridge {
namespace {

robot::RobotModel TwoJoints() {
  robot::RobotModel m;
  m.name = "two";
  for (const char* n : {"a", "b"}) {
    robot::Joint j = robot::DhJoint(n, false, 0.3, 0, 0);
    j.lower = -1, j.upper = 1, j.max_velocity = 2;
    m.joints.push_back(j);
  }
  return m;
}

class Server : public ::testing::Test {
 protected:
  void SetUp() override {
    RobotServerOptions o;
    o.port = 0;
    o.control_period_s = 0.002;
    server_ = std::make_unique<SimulatedRobotServer>(o, TwoJoints());
    thread_ = std::thread([this] { server_->Serve(stop_); });
  }
  void TearDown() override {
    stop_ = true;
    thread_.join();
  }
  std::unique_ptr<BridgeClient> Client() {
    return std::make_unique<BridgeClient>("127.0.0.1", server_->port());
  }
  // Polls until the robot stops (the test waits for a state, it never times the server).
  static Json WaitStopped(BridgeClient& c) {
    for (int i = 0; i < 20000; ++i) {
      Json s = c.Request({{"op", "state"}});
      if (!s["moving"].get<bool>()) return s;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ADD_FAILURE() << "the robot never stopped";
    return {};
  }
  static Json Move(double duration_s, double to) {
    return {{"op", "move_joints"},
            {"joint_names", {"a", "b"}},
            {"t", {0.0, duration_s / 2, duration_s}},
            {"q", {{0.0, 0.0}, {to / 2, -to / 4}, {to, -to / 2}}}};
  }
  std::atomic<bool> stop_{false};
  std::unique_ptr<SimulatedRobotServer> server_;
  std::thread thread_;
};

TEST_F(Server, HelloNamesTheRobotAndItsJoints) {
  const Json h = Client()->Request({{"op", "hello"}});
  EXPECT_EQ(h["robot"], "two");
  EXPECT_EQ(h["joint_names"], Json({"a", "b"}));
  EXPECT_EQ(h["protocol"], kProtocolVersion);
}

TEST_F(Server, RunsATrajectoryToItsLastWaypointExactly) {
  auto c = Client();
  c->Request(Move(0.1, 0.15));
  const Json s = WaitStopped(*c);
  EXPECT_EQ(s["stopped_by"], "end");
  EXPECT_EQ(s["q"], Json({0.15, -0.075}));
  EXPECT_EQ(s["trajectories"], 1);
}

TEST_F(Server, HaltStopsAtOnceAndTheRobotHolds) {
  auto c = Client();
  c->Request({{"op", "set_speed"}, {"fraction", 0.01}});  // 0.4 s of motion takes 40 s
  c->Request(Move(0.4, 0.15));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const Json h = c->Request({{"op", "halt"}});
  EXPECT_FALSE(h["moving"].get<bool>());
  EXPECT_EQ(h["stopped_by"], "halt");
  EXPECT_NE(h["q"], Json({0.15, -0.075}));
  const int64_t ticks = h["ticks"];
  Json later;
  do {
    later = c->Request({{"op", "state"}});
  } while (later["ticks"].get<int64_t>() < ticks + 5);  // five more control periods
  EXPECT_EQ(later["q"], h["q"]);
}

TEST_F(Server, ADroppedClientStopsItsMotion) {
  auto a = Client();
  a->Request({{"op", "set_speed"}, {"fraction", 0.01}});
  a->Request(Move(0.4, 0.15));
  a->Close();
  auto b = Client();
  const Json s = WaitStopped(*b);
  EXPECT_EQ(s["stopped_by"], "disconnect");
  EXPECT_NE(s["q"], Json({0.15, -0.075}));
}

TEST_F(Server, RefusesWhatTheRobotCannotDo) {
  auto c = Client();
  Json m = Move(0.1, 0.15);
  m["joint_names"] = {"a", "x"};
  EXPECT_THROW(c->Request(m), Error);
  EXPECT_THROW(c->Request(Move(0.1, 3.0)), Error);   // outside [-1, 1]
  EXPECT_THROW(c->Request(Move(0.01, 0.9)), Error);  // 90 rad/s, limit 2
  Json elsewhere = Move(0.1, 0.15);
  elsewhere["q"][0] = {0.5, 0.0};
  EXPECT_THROW(c->Request(elsewhere), Error);  // does not start where the robot is
  EXPECT_THROW(c->Request({{"op", "fly"}}), Error);
  EXPECT_THROW(c->Request({{"op", "set_speed"}, {"fraction", 2}}), Error);
  EXPECT_EQ(c->Request({{"op", "state"}})["trajectories"], 0);
  c->Request({{"op", "set_speed"}, {"fraction", 0.01}});
  c->Request(Move(0.4, 0.15));
  EXPECT_THROW(c->Request(Move(0.4, 0.15)), Error);  // busy
  EXPECT_THROW(c->Request({{"op", "gripper"}, {"action", "close"}}), Error);
}

TEST(Protocol, HostPort) {
  EXPECT_EQ(ParseHostPort("127.0.0.1:7007"), std::make_pair(std::string("127.0.0.1"), 7007));
  EXPECT_THROW(ParseHostPort("7007"), Error);
  EXPECT_THROW(ParseHostPort("h:70000"), Error);
  EXPECT_THROW(ParseHostPort("h:7x"), Error);
}

}  // namespace
}  // namespace pbdvr::bridge
