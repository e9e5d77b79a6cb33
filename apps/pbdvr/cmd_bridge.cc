// The robot execution bridge: `pbdvr robot-server --simulated` (the robot side) and
// `pbdvr execute PROGRAM.json --robot-server HOST:PORT` (a program that passed simulation,
// streamed to the robot). Protocol: docs/bridge.md.

#include <csignal>

#include <fmt/format.h>

#include "cli_options.h"
#include "cli_programs.h"
#include "cli_robots.h"
#include "pbdvr/bridge/execute.h"
#include "pbdvr/bridge/protocol.h"
#include "pbdvr/bridge/robot_server.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/robot/arm/model.h"
#include "pbdvr/robot/sim/program_sim.h"

namespace pbdvr::cli {
namespace {

std::atomic<bool> g_signalled{false};
void OnSignal(int) { g_signalled = true; }

void CatchSignals() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}

void AddRobotServer(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "robot-server",
      "A simulated robot behind the execution bridge: executes joint trajectories on the "
      "robot model within its limits and reports its state, until Ctrl-C");
  SetExamples(
      cmd,
      {"pbdvr robot-server --simulated --robot puma560 --server.port 0 --server.port_file port.txt "
       "& sleep 1; kill -INT %1"},
      "",
      "Listens on 127.0.0.1 unless --server.host says otherwise. Protocol: docs/bridge.md.\nIn the "
      "background, on any free port (written to port.txt); Ctrl-C or kill -INT stops it.");
  struct State : StageFlags<bridge::RobotServerOptions> {
    std::string robot = "puma560";
    bool simulated = false;
  };
  auto st = std::make_shared<State>();
  cmd->add_flag("--simulated", st->simulated,
                "simulate the robot on its model (the only kind of server pbdvr has)")
      ->required();
  cmd->add_option("--robot", st->robot, "robot name or model file (as for simulate)");
  st->Bind(cmd, "server");
  cmd->callback([st] {
    st->Resolve();
    bridge::SimulatedRobotServer server(st->options, RobotFromArg(st->robot));
    CatchSignals();
    fmt::print("robot-server: simulated {} on {}:{} (control period {} s)\n", st->robot,
               st->options.host, server.port(), st->options.control_period_s);
    std::fflush(stdout);
    server.Serve(g_signalled);
    fmt::print("robot-server: stopped\n");
  });
}

void AddExecute(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "execute",
      "Stream a task program to a robot server: simulated first (the same check as `pbdvr "
      "simulate`), and sent only when every basic task passes");
  SetExamples(cmd,
              {"pbdvr synth ch3-exp1 --seed 1 -o c1.db",
               "pbdvr tasks c1.db --workspace datasets/scenes/ch3-exp1.json -o c1.json",
               "pbdvr robot-server --simulated --robot puma560 --server.port 0 --server.port_file "
               "port.txt --server.time_scale 100 & sleep 1 && pbdvr execute c1.json --robot "
               "puma560 --robot-server 127.0.0.1:$(cat port.txt) && kill -INT %1"},
              "(--server.time_scale 100 runs the robot 100 times faster than real time.)",
              "Ctrl-C halts the robot. Exit 0 when the program ran to its end, 1 when it failed "
              "in\nsimulation (nothing is sent) or was halted.");
  struct State : StageFlags<bridge::ExecuteOptions> {
    std::string input, robot = "puma560", scene_path, server;
    robot::SimulateOptions simulate;
    robot::ProgramSimOptions program;
  };
  auto st = std::make_shared<State>();
  cmd->add_option("PROGRAM", st->input, "task program JSON (pbdvr tasks)")->required();
  cmd->add_option("--robot-server", st->server, "HOST:PORT of the robot server")->required();
  cmd->add_option("--robot", st->robot, "robot model the program is simulated on");
  cmd->add_option("--scene", st->scene_path, "scene JSON (default: the program's workspace)");
  st->Add(st->simulate, "simulate");
  st->Add(st->program, "program");
  st->Bind(cmd, "execute");
  cmd->callback([st, &ctx] {
    st->Resolve();
    const auto [host, port] = bridge::ParseHostPort(st->server);
    const Json input = ReadJsonFile(st->input);
    if (!robot::IsTaskProgram(input))
      Fail("{}: not a task program (pbdvr tasks writes one)", st->input);
    const robot::TaskProgram program = robot::ReadTaskProgram(input, st->input);
    ChooseProgramPlacement(program, st->simulate, &st->program);
    const auto sim = robot::SimulateProgram(st->program, st->simulate, RobotFromArg(st->robot),
                                            program, robot::ProgramScene(program, st->scene_path));
    if (!sim.passed) {
      Fail("{}: fails in simulation, not sent to the robot: {}", st->input, sim.failing_step);
    }
    bridge::BridgeClient client(host, port);
    CatchSignals();
    const auto r = bridge::ExecuteProgram(st->options, client, sim, g_signalled);
    if (!r.completed) {
      fmt::print(stderr, "pbdvr: execute: stopped ({}) after {} trajectories\n",
                 r.final_state.value("stopped_by", "?"), r.trajectories_sent);
      ctx.exit_code = 1;
      return;
    }
    fmt::print("{}\n", r.summary);
  });
}

}  // namespace

void AddCommands_bridge(CLI::App& app, Context& ctx) {
  AddRobotServer(app);
  AddExecute(app, ctx);
}

}  // namespace pbdvr::cli
