#include "pbdvr/bridge/robot_server.h"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "pbdvr/bridge/protocol.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::bridge {
namespace {

using Clock = std::chrono::steady_clock;

struct Motion {
  std::vector<double> t_s;
  std::vector<std::vector<double>> q;
  double time_s = 0;  // trajectory time reached
  int owner = -1;     // client id that started it
};

std::vector<double> Interpolate(const Motion& m, double t) {
  if (t >= m.t_s.back()) return m.q.back();
  std::size_t i = 1;
  while (m.t_s[i] < t) ++i;
  const double f = (t - m.t_s[i - 1]) / (m.t_s[i] - m.t_s[i - 1]);
  std::vector<double> q(m.q[i].size());
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = m.q[i - 1][j] + f * (m.q[i][j] - m.q[i - 1][j]);
  return q;
}

}  // namespace

struct SimulatedRobotServer::Impl {
  RobotServerOptions options;
  robot::RobotModel model;
  int listen_fd = -1;
  std::mutex mutex;
  std::vector<double> q;
  std::optional<Motion> motion;
  double speed = 1.0;
  bool gripper_closed = false;
  std::string stopped_by = "none";
  int64_t trajectories = 0, ticks = 0;

  Json State() const {
    return {{"ok", true},
            {"q", q},
            {"moving", motion.has_value()},
            {"speed", speed},
            {"gripper", gripper_closed ? "closed" : "open"},
            {"trajectories", trajectories},
            {"stopped_by", stopped_by},
            {"ticks", ticks}};
  }

  // Refuses a trajectory that does not fit the robot, leave the limits or start elsewhere.
  std::string CheckMove(const Json& r, Motion* m) const {
    std::vector<std::string> names;
    try {
      names = r.at("joint_names").get<std::vector<std::string>>();
      m->t_s = r.at("t").get<std::vector<double>>();
      m->q = r.at("q").get<std::vector<std::vector<double>>>();
    } catch (const std::exception&) {
      return "move_joints needs joint_names, t and q";
    }
    if (static_cast<int>(names.size()) != model.dof())
      return fmt::format("{} has {} joints", model.name, model.dof());
    for (int j = 0; j < model.dof(); ++j) {
      if (names[j] != model.joints[j].name)
        return fmt::format("joint {} is {}, not {}", j, model.joints[j].name, names[j]);
    }
    if (m->t_s.size() < 2 || m->t_s.size() != m->q.size())
      return "t and q need the same length, at least 2";
    if (m->t_s[0] != 0) return "t must start at 0";
    for (std::size_t i = 0; i < m->q.size(); ++i) {
      if (m->q[i].size() != names.size())
        return fmt::format("q[{}] has {} values", i, m->q[i].size());
      if (i > 0 && !(m->t_s[i] > m->t_s[i - 1])) return fmt::format("t[{}] does not increase", i);
      for (int j = 0; j < model.dof(); ++j) {
        const auto& joint = model.joints[j];
        const double v = m->q[i][j];
        if (!std::isfinite(v) || v < joint.lower - 1e-9 || v > joint.upper + 1e-9) {
          return fmt::format("waypoint {}: joint {} at {} is outside its limits", i, joint.name, v);
        }
        if (i > 0 && std::abs(v - m->q[i - 1][j]) / (m->t_s[i] - m->t_s[i - 1]) >
                         joint.max_velocity * (1 + 1e-9)) {
          return fmt::format("waypoint {}: joint {} is over its speed limit", i, joint.name);
        }
      }
    }
    for (int j = 0; j < model.dof(); ++j) {
      if (std::abs(m->q[0][j] - q[j]) > 1e-6)
        return "the trajectory does not start where the robot is";
    }
    return {};
  }

  Json Handle(const Json& r, int client) {
    const std::string op = r.value("op", "");
    std::lock_guard<std::mutex> lock(mutex);
    auto error = [](const std::string& e) { return Json{{"ok", false}, {"error", e}}; };
    if (op == "hello") {
      std::vector<std::string> names;
      for (const auto& j : model.joints) names.push_back(j.name);
      return {{"ok", true},           {"protocol", kProtocolVersion},
              {"robot", model.name},  {"dof", model.dof()},
              {"joint_names", names}, {"control_period_s", options.control_period_s}};
    }
    if (op == "state") return State();
    if (op == "set_speed") {
      const double f = r.value("fraction", 0.0);
      if (!(f > 0 && f <= 1)) return error("fraction must be in (0, 1]");
      speed = f;
      return State();
    }
    if (op == "gripper") {
      const std::string a = r.value("action", "");
      if (a != "open" && a != "close") return error("action must be open or close");
      if (motion) return error("busy: the robot is moving");
      gripper_closed = a == "close";
      return State();
    }
    if (op == "move_joints") {
      if (motion) return error("busy: the robot is moving");
      Motion m;
      if (std::string why = CheckMove(r, &m); !why.empty()) return error(why);
      m.owner = client;
      motion = std::move(m);
      stopped_by = "none";
      ++trajectories;
      return State();
    }
    if (op == "halt") {  // the robot holds where the last control tick put it
      if (motion) motion.reset(), stopped_by = "halt";
      return State();
    }
    return error(
        fmt::format("unknown op '{}' (hello, state, set_speed, move_joints, gripper, halt)", op));
  }

  // One control period: advance the motion, or stop it on a halt.
  void Tick() {
    std::lock_guard<std::mutex> lock(mutex);
    ++ticks;
    if (!motion) return;
    motion->time_s += options.control_period_s * speed * options.time_scale;
    q = Interpolate(*motion, motion->time_s);
    if (motion->time_s >= motion->t_s.back()) motion.reset(), stopped_by = "end";
  }

  void Disconnected(int client) {
    std::lock_guard<std::mutex> lock(mutex);
    if (motion && motion->owner == client) motion.reset(), stopped_by = "disconnect";
  }

  void ServeClient(int fd, int client, const std::atomic<bool>& stop) {
    try {
      while (!stop) {
        pollfd p{fd, POLLIN, 0};
        const int rc = ::poll(&p, 1, 50);
        if (rc == 0) continue;
        Json request;
        if (rc < 0 || !ReceiveFrame(fd, &request)) break;
        SendFrame(fd, Handle(request, client));
      }
    } catch (const Error&) {
      // A client that sends garbage or vanishes mid-frame is dropped like a disconnect.
    }
    Disconnected(client);
    ::close(fd);
  }
};

std::string RobotServerOptions::Check() const {
  if (port < 0 || port > 65535) return "server.port must be 0..65535";
  if (!(time_scale >= 0.01 && time_scale <= 1000)) return "server.time_scale must be in 0.01..1000";
  if (!(control_period_s >= 0.001 && control_period_s <= 0.1))
    return "server.control_period_s must be in 0.001..0.1";
  return {};
}

void RobotServerOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "host", &host, "IPv4 address to listen on (127.0.0.1: this machine only)");
  r.Add(s, "port", &port, "TCP port (0: any free port)");
  r.Add(s, "control_period_s", &control_period_s, "time between control ticks (s)");
  r.Add(s, "time_scale", &time_scale,
        "robot seconds per wall-clock second (1: real time; more: faster, for tests and demos)");
  r.Add(s, "port_file", &port_file, "write the port here once listening (for scripts)");
}

SimulatedRobotServer::SimulatedRobotServer(const RobotServerOptions& options,
                                           robot::RobotModel model)
    : impl_(std::make_unique<Impl>()) {
  if (std::string why = options.Check(); !why.empty()) Fail("{}", why);
  impl_->options = options;
  impl_->model = std::move(model);
  impl_->q.assign(static_cast<std::size_t>(impl_->model.dof()), 0.0);
  for (std::size_t j = 0; j < impl_->q.size(); ++j) {  // at rest at 0, or the nearest limit
    const auto& joint = impl_->model.joints[j];
    impl_->q[j] = std::clamp(0.0, joint.lower, joint.upper);
  }
  impl_->listen_fd = Listen(options.host, options.port);
  if (!options.port_file.empty()) WriteFileAtomic(options.port_file, std::to_string(port()) + "\n");
}

SimulatedRobotServer::~SimulatedRobotServer() {
  if (impl_->listen_fd >= 0) ::close(impl_->listen_fd);
}

int SimulatedRobotServer::port() const { return LocalPort(impl_->listen_fd); }

void SimulatedRobotServer::Serve(const std::atomic<bool>& stop) {
  std::thread control([this, &stop] {
    auto next = Clock::now();
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(impl_->options.control_period_s));
    while (!stop) {
      next += period;
      std::this_thread::sleep_until(next);
      impl_->Tick();
    }
  });
  std::vector<std::thread> clients;
  int next_client = 0;
  while (!stop) {
    pollfd p{impl_->listen_fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const int fd = ::accept(impl_->listen_fd, nullptr, nullptr);
    if (fd < 0) continue;
    clients.emplace_back(
        [this, fd, id = next_client++, &stop] { impl_->ServeClient(fd, id, stop); });
  }
  for (auto& c : clients) c.join();
  control.join();
}

}  // namespace pbdvr::bridge
