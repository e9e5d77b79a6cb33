// Robot models: inspect an arm, a URDF file or an arm+gripper composition at a joint vector.

#include <fmt/format.h>

#include "cli_options.h"
#include "cli_robots.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/robot/arm/model_info.h"
#include "pbdvr/robot/arm/urdf.h"

namespace pbdvr::cli {

void AddCommands_models(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "robot-model",
      "Load a robot model (DH JSON, URDF, or ARM+GRIPPER) and report its joints, tool pose, "
      "link frames, collision capsules and fingertips at a joint vector");
  SetExamples(
      cmd,
      {"pbdvr robot-model puma560+barrett --q 0,45,-90,0,30,0 --closure 0.5 -o m.json",
       "pbdvr robot-model datasets/robots/puma560.urdf --urdf.tip link6"},
      "",
      "Joint values in degrees (metres for prismatic joints), default: mid-range of the "
      "limits.\nWrites the model as JSON with -o (link frames base_from_link_0..n then the tool).");
  struct State : StageFlags<robot::UrdfOptions> {
    std::string robot, out;
    std::vector<double> q_deg;
    double closure = 0.0;
    double spread_deg = 0.0;
  };
  auto st = std::make_shared<State>();
  cmd->add_option("ROBOT", st->robot, "robot name, model file (.json, .urdf) or ARM+GRIPPER")
      ->required();
  cmd->add_option("--q", st->q_deg, "joint values, deg (m for prismatic), comma separated")
      ->delimiter(',');
  cmd->add_option("--closure", st->closure, "gripper closure, 0 open .. 1 closed");
  CLI::Option* spread_flag = cmd->add_option("--spread-deg", st->spread_deg,
                                             "Barrett spread, deg (default: the gripper's)");
  cmd->add_option("-o,--output", st->out, "model JSON to write");
  st->Bind(cmd, "urdf");
  cmd->callback([st, spread_flag, &ctx] {
    st->Resolve();
    const bool is_urdf = st->robot.size() > 5 && st->robot.ends_with(".urdf");
    const robot::RobotModel model =
        is_urdf ? robot::LoadUrdfRobot(st->robot, st->options) : RobotFromArg(st->robot);
    Eigen::VectorXd q = model.Home();
    if (!st->q_deg.empty()) {
      if (static_cast<int>(st->q_deg.size()) != model.dof()) {
        throw UsageError(fmt::format("--q has {} values, {} has {} joints", st->q_deg.size(),
                                     model.name, model.dof()));
      }
      for (int i = 0; i < model.dof(); ++i) {
        q[i] = st->q_deg[static_cast<size_t>(i)] *
               (model.joints[static_cast<size_t>(i)].prismatic ? 1.0 : M_PI / 180);
      }
    }
    const double spread = spread_flag->count() > 0 || !model.gripper
                              ? st->spread_deg * M_PI / 180
                              : model.gripper->default_spread_rad;
    const robot::ModelInfo info =
        robot::DescribeModel(model, q, st->closure, model.gripper ? spread : 0.0);
    if (!st->out.empty()) WriteJsonFile(st->out, info.json);
    fmt::print("{}\n", info.summary);
    (void)ctx;
  });
}

}  // namespace pbdvr::cli
