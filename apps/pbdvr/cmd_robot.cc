// Robot simulation: the preview of a robot-ready trajectory on a robot model.

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/robot/simulate.h"
#include "pbdvr/scene/scene.h"

namespace pbdvr::cli {

void AddCommands_robot(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "simulate",
      "Follow a robot-ready trajectory with a robot by inverse kinematics and check every "
      "waypoint: reachability, joint limits, joint speeds, arm collisions with the scene. "
      "Exit 0 on pass, 1 on fail naming the first failing waypoint");
  cmd->footer(
      "Writes DIR/joints.csv (t,<joints>), DIR/joints.json and DIR/verdict.json.\n"
      "Position-only waypoints are followed with the tool pointing down.\n"
      "Example:\n"
      "  pbdvr trajectory curve.json --speed 0.1 --max-accel 0.5 -o traj.json\n"
      "  pbdvr simulate traj.json --robot puma560 --simulate.base_x_m -0.5 -o /tmp/sim");
  struct State {
    std::string input, robot = "puma560", scene_path, out;
    robot::SimulateOptions options;
    OptionRegistry registry;
    std::unique_ptr<OptionBinding> binding;
  };
  auto st = std::make_shared<State>();
  cmd->add_option("TRAJECTORY", st->input, "robot-ready trajectory JSON")->required();
  cmd->add_option("--robot", st->robot, "robot name (puma560, manus, spider) or model file");
  cmd->add_option("--scene", st->scene_path, "scene JSON for collision checks");
  cmd->add_option("-o,--output", st->out, "output folder")->required();
  st->options.Describe(st->registry, "simulate");
  st->binding = std::make_unique<OptionBinding>(cmd, &st->registry);
  cmd->callback([st, &ctx] {
    st->binding->Resolve();
    if (const auto why = st->options.Check(); !why.empty()) throw UsageError(why);
    const robot::RobotModel model = robot::LoadRobotModel(st->robot);
    const auto waypoints = robot::ReadTrajectoryWaypoints(ReadJsonFile(st->input), st->input);
    std::optional<scene::Scene> scene;
    if (!st->scene_path.empty()) scene = scene::ReadScene(st->scene_path);
    const auto result =
        robot::SimulateTrajectory(st->options, model, waypoints, scene ? &*scene : nullptr);
    AtomicDir dir(st->out);
    WriteFileAtomic(dir.Path("joints.csv"), robot::JointsCsv(result, model));
    Json verdict = robot::SimulationToJson(result, model);
    WriteJsonFile(dir.Path("joints.json"), Json{{"robot", model.name},
                                                {"joint_names", verdict["joint_names"]},
                                                {"t", verdict["t"]},
                                                {"q", verdict["q"]}});
    verdict.erase("q");
    verdict.erase("t");
    WriteJsonFile(dir.Path("verdict.json"), verdict);
    WriteFileAtomic(dir.Path("config.toml"), ResolvedConfig(st->registry, ctx));
    dir.Commit();
    fmt::print("{}\n", result.summary);
    if (!result.passed) ctx.exit_code = 1;
  });
}

}  // namespace pbdvr::cli
