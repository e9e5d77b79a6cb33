#pragma once
// A simulated robot behind the bridge protocol: it executes joint trajectories on a robot
// model in real time, one control period at a time, within the model's joint limits and
// speeds, and reports its state. A halt stops the motion at once (the robot holds the pose of
// the last control tick, so within one control period); a client that disconnects while its
// motion runs stops the robot the same way.

#include <atomic>
#include <memory>
#include <string>

#include "pbdvr/robot/arm/model.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::bridge {

struct RobotServerOptions {
  std::string host = "127.0.0.1";   // address to listen on (loopback: this machine only)
  int port = 7007;                  // TCP port (0: any free port, see port_file)
  double control_period_s = 0.008;  // time between control ticks
  double time_scale = 1.0;          // robot seconds per wall-clock second (>1: faster, for tests)
  std::string port_file;            // when set, the port is written there once listening

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section = "server");
};

class SimulatedRobotServer {
 public:
  SimulatedRobotServer(const RobotServerOptions& options, robot::RobotModel model);
  ~SimulatedRobotServer();
  int port() const;
  // Serves clients until `stop` becomes true (checked every control period).
  void Serve(const std::atomic<bool>& stop);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pbdvr::bridge
