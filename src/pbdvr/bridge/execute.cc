#include "pbdvr/bridge/execute.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <thread>

#include <fmt/format.h>

#include "pbdvr/bridge/protocol.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::bridge {
namespace {

std::vector<double> Vec(const Eigen::VectorXd& q) { return {q.data(), q.data() + q.size()}; }

// A joint move from `from` to `to` at `ratio` of each joint's speed limit, smooth at both ends
// (smoothstep: peak speed 1.5x the mean), sampled every 20 ms.
Json ApproachMove(const robot::RobotModel& m, const std::vector<double>& from,
                  const std::vector<double>& to, double ratio) {
  double duration = 0.5;
  for (int j = 0; j < m.dof(); ++j) {
    duration =
        std::max(duration, 1.5 * std::abs(to[j] - from[j]) / (ratio * m.joints[j].max_velocity));
  }
  const int n = std::max(2, static_cast<int>(std::ceil(duration / 0.02)) + 1);
  Json t = Json::array(), q = Json::array();
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1), w = s * s * (3 - 2 * s);
    std::vector<double> qi(from.size());
    for (std::size_t j = 0; j < qi.size(); ++j)
      qi[j] = i + 1 == n ? to[j] : from[j] + w * (to[j] - from[j]);
    t.push_back(s * duration);
    q.push_back(qi);
  }
  return {{"t", t}, {"q", q}};
}

}  // namespace

BridgeClient::BridgeClient(const std::string& host, int port) : fd_(Connect(host, port)) {}
BridgeClient::~BridgeClient() { Close(); }

void BridgeClient::Close() {
  if (fd_ >= 0) ::close(fd_), fd_ = -1;
}

Json BridgeClient::Request(const Json& request) {
  if (fd_ < 0) Fail("bridge: the connection is closed");
  SendFrame(fd_, request);
  Json reply;
  if (!ReceiveFrame(fd_, &reply)) Fail("bridge: the robot server closed the connection");
  if (!reply.value("ok", false)) {
    Fail("robot server refused '{}': {}", request.value("op", "?"),
         reply.value("error", "no reason given"));
  }
  return reply;
}

std::string ExecuteOptions::Check() const {
  if (!(speed_fraction > 0 && speed_fraction <= 1))
    return "execute.speed_fraction must be in (0, 1]";
  if (!(approach_speed_ratio > 0 && approach_speed_ratio <= 1))
    return "execute.approach_speed_ratio must be in (0, 1]";
  if (!(poll_period_s > 0 && poll_period_s <= 1)) return "execute.poll_period_s must be in (0, 1]";
  return {};
}

void ExecuteOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "speed_fraction", &speed_fraction,
        "fraction of the programmed speeds the robot runs at");
  r.Add(s, "approach_speed_ratio", &approach_speed_ratio,
        "joint speed of the move to the program's start, as a fraction of each joint's limit");
  r.Add(s, "poll_period_s", &poll_period_s,
        "how often the client asks whether a motion has ended (s)");
}

ExecuteResult ExecuteProgram(const ExecuteOptions& options, BridgeClient& client,
                             const robot::ProgramSimulationResult& sim,
                             const std::atomic<bool>& interrupt) {
  if (!sim.passed)
    Fail("the program fails in simulation ({}): not sent to the robot", sim.failing_step);
  const robot::RobotModel& model = sim.model;
  const Json hello = client.Request({{"op", "hello"}});
  std::vector<std::string> names;
  for (const auto& j : model.joints) names.push_back(j.name);
  if (hello.value("joint_names", std::vector<std::string>{}) != names) {
    Fail("the robot server drives '{}', whose joints differ from {}'s", hello.value("robot", "?"),
         model.name);
  }
  client.Request({{"op", "set_speed"}, {"fraction", options.speed_fraction}});
  ExecuteResult r;
  auto wait = [&] {  // until the motion ends; a signal halts the robot
    while (true) {
      Json s = client.Request({{"op", "state"}});
      if (interrupt) s = client.Request({{"op", "halt"}});
      if (!s.value("moving", false)) return s;
      std::this_thread::sleep_for(std::chrono::duration<double>(options.poll_period_s));
    }
  };
  auto move = [&](Json m) {
    m["op"] = "move_joints";
    m["joint_names"] = names;
    client.Request(m);
    ++r.trajectories_sent;
    r.final_state = wait();
    return r.final_state.value("stopped_by", "") == "end";
  };
  const auto& q = sim.motion.q;
  const auto& t = sim.motion.t_s;
  const std::vector<double> now =
      client.Request({{"op", "state"}}).at("q").get<std::vector<double>>();
  if (!move(ApproachMove(model, now, Vec(q.front()), options.approach_speed_ratio))) return r;
  for (const auto& step : sim.steps) {
    if (step.text.rfind("AttachObj", 0) == 0 || step.text.rfind("DetachObj", 0) == 0) {
      const bool close = step.text.rfind("AttachObj", 0) == 0;
      r.final_state = client.Request({{"op", "gripper"}, {"action", close ? "close" : "open"}});
      ++r.gripper_commands;
      continue;
    }
    // The step's waypoints, from the one the robot stands on.
    const std::size_t s = step.first_waypoint > 0 ? step.first_waypoint - 1 : 0;
    if (step.end_waypoint <= s + 1) continue;
    Json tt = Json::array(), qq = Json::array();
    for (std::size_t i = s; i < step.end_waypoint; ++i)
      tt.push_back(t[i] - t[s]), qq.push_back(Vec(q[i]));
    if (!move({{"t", tt}, {"q", qq}})) return r;
  }
  r.completed = true;
  r.summary =
      fmt::format("executed {} on {}: {} joint trajectories, {} gripper commands", model.name,
                  hello.value("robot", "?"), r.trajectories_sent, r.gripper_commands);
  return r;
}

}  // namespace pbdvr::bridge
