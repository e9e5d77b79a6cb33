// Robot simulation: the preview of a robot-ready trajectory or a task program on a robot model,
// and the collision repair of a trajectory.

#include <fmt/format.h>

#include "cli_options.h"
#include "cli_programs.h"
#include "cli_robots.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/robot/repair/repair.h"
#include "pbdvr/robot/sim/program_sim.h"
#include "pbdvr/robot/sim/simulate.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/session.h"
#include "pbdvr/task/demonstration.h"

namespace pbdvr::cli {
namespace {

void WriteJoints(const AtomicDir& dir, const robot::SimulationResult& result,
                 const robot::RobotModel& model) {
  WriteFileAtomic(dir.Path("joints.csv"), robot::JointsCsv(result, model));
  WriteJsonFile(dir.Path("joints.json"), robot::JointsJson(result, model));
}

Json TrajectoryVerdict(const robot::SimulationResult& result, const robot::RobotModel& model) {
  Json verdict = robot::SimulationToJson(result, model);
  verdict.erase("q");
  verdict.erase("t");
  verdict["kind"] = "trajectory";
  return verdict;
}

}  // namespace

void AddCommands_robot(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "simulate",
      "Preview before execution: follow a robot-ready trajectory or run a task program "
      "(program.json of `pbdvr tasks`) with a robot, by inverse kinematics, and check every "
      "waypoint and basic task: reachability, joint limits, joint speeds, collisions of the arm "
      "and the carried object with the scene, attach preconditions. Exit 0 on pass, 1 on fail "
      "naming the first failing waypoint or basic task. --repair replans the colliding sections "
      "of a trajectory (OMPL RRT-Connect, NURBS refit)");
  SetExamples(
      cmd,
      {"pbdvr synth ch3-exp1 --seed 1 -o c1.db",
       "pbdvr tasks c1.db --workspace datasets/scenes/ch3-exp1.json -o program.json",
       "pbdvr simulate program.json --robot puma560+barrett -o sim",
       "pbdvr synth ch4-exp3 --seed 1 -o e3",
       "pbdvr nurbs fit e3/demo.csv --method lsq --control-points 9 -o e3/curve.json",
       "pbdvr trajectory e3/curve.json --speed 0.1 --max-accel 0.5 -o e3/traj.json",
       "pbdvr simulate e3/traj.json --robot puma560+parallel_jaw --simulate.base_x_m -0.3 "
       "--simulate.base_z_m -0.2 --scene datasets/scenes/ch4-exp3.json --repair -o repaired"},
      "(The last one: experiment 3 of chapter 4, a path through a box, replanned around it.)",
      "Writes DIR/joints.csv (t,<joints>), DIR/joints.json, DIR/verdict.json and, for a "
      "task\nprogram, DIR/steps.csv (one row per basic task); with --repair "
      "also\nDIR/repaired_trajectory.json (the verdict is then the repaired trajectory's "
      "and\nDIR/original_verdict.json the original's).\nA program is simulated in its workspace "
      "(datasets/scenes/<workspace>.json) unless --scene\nis given; ch3-* workspaces put the robot "
      "base at the documented placement (program.placement).\nA bare arm gets a 15 cm on-off "
      "gripper (program.bare_arm_gripper_length_m).\nPosition-only trajectory waypoints are "
      "followed with the tool pointing down; a pregrasp\nplan (pbdvr grasp pregrasp) with the "
      "demonstrated hand orientation (tool z into the palm).");
  struct State : StageFlags<robot::SimulateOptions> {
    std::string input, robot = "puma560", scene_path, out;
    bool repair = false;
    robot::ProgramSimOptions program;
    robot::RepairOptions repair_options;
  };
  auto st = std::make_shared<State>();
  cmd->add_option("INPUT", st->input, "robot-ready trajectory, task program or pregrasp plan JSON")
      ->required();
  cmd->add_option("--robot", st->robot,
                  "robot name (puma560, manus, spider, ARM+GRIPPER such as puma560+barrett) or "
                  "model file");
  cmd->add_option("--scene", st->scene_path, "scene JSON (default for a program: its workspace)");
  cmd->add_flag("--repair", st->repair,
                "replan colliding sections of the trajectory and write repaired_trajectory.json");
  cmd->add_option("-o,--output", st->out, "output folder")->required();
  st->Add(st->options, "simulate");
  st->Add(st->program, "program");
  st->Add(st->repair_options, "repair");
  st->Bind(cmd);
  cmd->callback([st, &ctx] {
    st->Resolve();
    const robot::RobotModel model = RobotFromArg(st->robot);
    const Json input = ReadJsonFile(st->input);
    std::optional<scene::Scene> scene;
    if (!st->scene_path.empty()) scene = scene::ReadScene(st->scene_path);

    if (robot::IsTaskProgram(input)) {
      if (st->repair) throw UsageError("--repair applies to trajectories, not to task programs");
      const robot::TaskProgram program = robot::ReadTaskProgram(input, st->input);
      if (!scene) scene = robot::ProgramScene(program, "");
      ChooseProgramPlacement(program, st->options, &st->program);
      const auto result = robot::SimulateProgram(st->program, st->options, model, program, *scene);
      AtomicDir dir(st->out);
      WriteJoints(dir, result.motion, result.model);
      WriteJsonFile(dir.Path("verdict.json"), robot::ProgramVerdictJson(result));
      WriteFileAtomic(dir.Path("steps.csv"), robot::StepsCsv(result));
      WriteFileAtomic(dir.Path("config.toml"), ResolvedConfig(st->registry, ctx));
      dir.Commit();
      fmt::print("{}\n", result.summary);
      if (!result.passed) ctx.exit_code = 1;
      return;
    }

    const bool pregrasp = robot::IsPregraspPlan(input);
    if (pregrasp && st->repair)
      throw UsageError("--repair applies to trajectories, not to pregrasp plans");
    const auto waypoints = pregrasp ? robot::ReadPregraspWaypoints(input, st->input)
                                    : robot::ReadTrajectoryWaypoints(input, st->input);
    const robot::SimulationResult original =
        robot::SimulateTrajectory(st->options, model, waypoints, scene ? &*scene : nullptr);
    if (!st->repair) {
      AtomicDir dir(st->out);
      WriteJoints(dir, original, model);
      WriteJsonFile(dir.Path("verdict.json"), TrajectoryVerdict(original, model));
      WriteFileAtomic(dir.Path("config.toml"), ResolvedConfig(st->registry, ctx));
      dir.Commit();
      fmt::print("{}\n", original.summary);
      if (!original.passed) ctx.exit_code = 1;
      return;
    }
    if (!scene) throw UsageError("--repair needs --scene (the obstacles to repair against)");
    const auto repaired = robot::RepairTrajectory(
        st->repair_options, st->options, model, robot::TrajectoryCurve(input, st->input),
        robot::TrajectoryTiming(input, st->input), *scene);
    if (repaired.status == robot::RepairStatus::kFailed) {
      Fail("{}: {}", st->input, repaired.message);
    }
    const Json repaired_json = robot::RepairedTrajectoryJson(repaired, st->repair_options);
    const auto result = robot::SimulateTrajectory(
        st->options, model, robot::ReadTrajectoryWaypoints(repaired_json, "repaired trajectory"),
        &*scene);
    AtomicDir dir(st->out);
    WriteJsonFile(dir.Path("repaired_trajectory.json"), repaired_json);
    WriteJoints(dir, result, model);
    Json verdict = TrajectoryVerdict(result, model);
    verdict["repair"] = repaired.summary;
    WriteJsonFile(dir.Path("verdict.json"), verdict);
    WriteJsonFile(dir.Path("original_verdict.json"), TrajectoryVerdict(original, model));
    WriteFileAtomic(dir.Path("config.toml"), ResolvedConfig(st->registry, ctx));
    dir.Commit();
    fmt::print("{}\n{}\n", repaired.summary, result.summary);
    if (!result.passed) ctx.exit_code = 1;
  });
}

}  // namespace pbdvr::cli
