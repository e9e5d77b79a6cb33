#pragma once
// The client side of the bridge: a connection to a robot server, and the execution of a task
// program that passed `simulate`: move to its first joint vector, then each basic task in
// order (a joint trajectory for every motion, the gripper for AttachObj / DetachObj).

#include <atomic>
#include <string>

#include "pbdvr/core/json.h"
#include "pbdvr/robot/sim/program_sim.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::bridge {

class BridgeClient {
 public:
  BridgeClient(const std::string& host, int port);
  ~BridgeClient();
  BridgeClient(const BridgeClient&) = delete;
  BridgeClient& operator=(const BridgeClient&) = delete;
  // Sends one request and returns the reply; throws pbdvr::Error with the server's message
  // when the reply is {"ok": false}.
  Json Request(const Json& request);
  void Close();

 private:
  int fd_ = -1;
};

struct ExecuteOptions {
  double speed_fraction = 1.0;         // of the programmed speeds, (0, 1]
  double approach_speed_ratio = 0.25;  // joint speed for the move to the start, of each limit
  double poll_period_s = 0.02;         // how often the client asks whether a motion ended

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section = "execute");
};

struct ExecuteResult {
  bool completed = false;  // false when interrupted (halted)
  int trajectories_sent = 0;
  int gripper_commands = 0;
  Json final_state;  // the server's last state reply
  std::string summary;
};

// Executes `sim` (which must have passed; throws otherwise) on the server behind `client`.
// `interrupt`, when it becomes true (a signal), halts the robot and returns.
ExecuteResult ExecuteProgram(const ExecuteOptions& options, BridgeClient& client,
                             const robot::ProgramSimulationResult& sim,
                             const std::atomic<bool>& interrupt);

}  // namespace pbdvr::bridge
