// pbdvr nurbs fit | eval | edit | info, and pbdvr trajectory: NURBS curves on their own
// (thesis 4.3.3, appendix A) and robot-ready trajectories from a fitted curve.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "cli_inputs.h"
#include "cli_options.h"
#include "cli_robots.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/export/controller_programs.h"
#include "pbdvr/nurbs/curve_io.h"
#include "pbdvr/nurbs/curve_sampling.h"
#include "pbdvr/nurbs/demo_fit.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/robot/arm/model.h"
#include "pbdvr/robot/sim/simulate.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/session.h"
#include "pbdvr/traj/trajectory_export.h"

namespace pbdvr::cli {
namespace {

// The demonstrations of demonstrations CSVs or sessions (files, folders, manifests) as point
// lists, positions read as `positions` says.
std::vector<nurbs::Points> ReadDemoPoints(const InputArgs& inputs, const PositionArgs& positions) {
  const auto demos = session::LoadDemonstrations(inputs.Expand(), positions.csv);
  if (demos.empty()) Fail("{}: no demonstration in the file", fmt::join(inputs.args, ", "));
  std::vector<nurbs::Points> out;
  for (const auto& d : demos) out.push_back(d.position_m);
  return out;
}

// Library errors about the data, prefixed with the file they came from.
template <class F>
auto WithSource(const std::string& path, F&& f) {
  try {
    return f();
  } catch (const UsageError&) {
    throw;
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0) throw;
    Fail("{}: {}", path, what);
  }
}

void AddFit(CLI::App* group) {
  struct State : StageFlags<nurbs::DemoFitOptions> {
    InputArgs inputs;
    PositionArgs positions;
    std::string output;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = group->add_subcommand(
      "fit", "fit a NURBS curve to the points of a demonstrations CSV (demo,t,x,y,z)");
  st->Add(st->options, "nurbs");
  st->Alias("nurbs.method", "method");
  st->Alias("nurbs.degree", "degree");
  st->Alias("nurbs.control_points", "control-points");
  st->Alias("nurbs.tolerance", "tolerance");
  st->Alias("nurbs.order", "order");
  st->Alias("nurbs.parameterization", "parameterization");
  st->Alias("nurbs.parameter_correction", "parameter-correction");
  st->positions.AddTo(*st);
  st->Bind(cmd);
  st->inputs.Add(cmd, "points", "demonstrations CSV(s) (demo,t,x,y,z) or session(s)");
  st->positions.AddFlags(cmd);
  cmd->add_option("-o,--output", st->output, "curve JSON to write")->required();
  SetExamples(cmd, {"pbdvr nurbs fit datasets/kinesthetic-3d/3D-pick-box.csv --rate-hz 97 --order "
                    "arclength --method lsq --control-points 12 -o box.json",
                    "pbdvr nurbs fit datasets/examples/pick-box-mm.csv --units mm --columns "
                    "demo=trial,t=time,x=px,y=py,z=pz --order arclength --method lsq "
                    "--control-points 12 -o mm.json"});
  cmd->callback([st] {
    st->Resolve();
    const std::string input = fmt::format("{}", fmt::join(st->inputs.args, ", "));
    const auto demos = ReadDemoPoints(st->inputs, st->positions);
    const nurbs::FitResult result =
        WithSource(input, [&] { return nurbs::FitDemonstrations(st->options, demos); });
    if (result.status != nurbs::FitStatus::kOk) Fail("{}: {}", input, result.message);
    nurbs::WriteCurveJson(st->output, result.curve);
    fmt::print("{} ({} demos) -> {}\n", result.summary(), demos.size(), st->output);
  });
}

void AddEval(CLI::App* group) {
  struct State {
    std::string curve, params, output;
    int samples = 0, derivatives = 0;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = group->add_subcommand("eval", "evaluate a curve (and derivatives) to CSV");
  SetExamples(cmd,
              {"pbdvr nurbs fit datasets/kinesthetic-3d/3D-pick-box.csv --rate-hz 97 --method lsq "
               "--control-points 12 -o box.json",
               "pbdvr nurbs eval box.json --samples 100 --derivatives 2 -o points.csv"},
              "Columns u,x,y,z, then d1x,d1y,d1z,... with --derivatives.");
  cmd->add_option("curve", st->curve, "curve JSON")->required();
  auto* samples = cmd->add_option("--samples", st->samples,
                                  "K parameters evenly spaced over the domain, ends included");
  auto* params = cmd->add_option("--params", st->params, "CSV with a column u");
  samples->excludes(params);
  cmd->add_option("--derivatives", st->derivatives,
                  "also write derivatives up to this order (columns d1x,d1y,d1z,...)")
      ->check(CLI::Range(0, 10));
  cmd->add_option("-o,--output", st->output, "points CSV to write")->required();
  cmd->callback([st] {
    if (st->params.empty() && st->samples <= 0) {
      throw UsageError("give --samples K (K >= 2) or --params u.csv");
    }
    if (st->params.empty() && st->samples < 2) throw UsageError("--samples must be at least 2");
    const nurbs::Curve c = nurbs::ReadCurveJson(st->curve);
    std::vector<double> us;
    if (!st->params.empty()) {
      const CsvTable t = ReadCsv(st->params);
      const int col = t.RequireColumn("u");
      if (t.num_rows() == 0) Fail("{}: no parameter rows", st->params);
      for (size_t i = 0; i < t.num_rows(); ++i) {
        const double u = t.Number(i, col);
        if (u < c.u_min() || u > c.u_max()) {
          t.FailAt(i, col,
                   fmt::format("u = {} is outside the curve's domain [{}, {}]", u, c.u_min(),
                               c.u_max()));
        }
        us.push_back(u);
      }
    } else {
      us = nurbs::EvenParameters(c, st->samples);
    }
    AtomicFile out(st->output);
    CsvWriter csv(out.stream());
    std::vector<std::string> header = {"u", "x", "y", "z"};
    for (int k = 1; k <= st->derivatives; ++k) {
      for (const char* a : {"x", "y", "z"}) header.push_back(fmt::format("d{}{}", k, a));
    }
    csv.Row(header);
    for (double u : us) {
      const auto d = c.Derivatives(u, st->derivatives);
      csv << u;
      for (const auto& v : d) csv << v.x() << v.y() << v.z();
      csv.End();
    }
    out.Commit();
    fmt::print("{} points of a degree {} curve -> {}\n", us.size(), c.degree(), st->output);
  });
}

void AddEdit(CLI::App* group) {
  struct State {
    std::string curve, output;
    std::vector<std::string> moves;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = group->add_subcommand(
      "edit", "move control points (local modification, thesis experiment 3)");
  SetExamples(cmd,
              {"pbdvr nurbs fit datasets/kinesthetic-3d/3D-pick-box.csv --rate-hz 97 --method lsq "
               "--control-points 12 -o box.json",
               "pbdvr nurbs edit box.json --move 5 0 0 0.02 --move 6 0 0 0.02 -o box_raised.json",
               "pbdvr nurbs info box_raised.json"});
  cmd->add_option("curve", st->curve, "curve JSON")->required();
  cmd->add_option("--move", st->moves,
                  "INDEX DX DY DZ: move control point INDEX by (m); repeatable")
      ->expected(4)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->required();
  cmd->add_option("-o,--output", st->output, "curve JSON to write")->required();
  cmd->callback([st] {
    if (st->moves.size() % 4 != 0) throw UsageError("--move takes INDEX DX DY DZ");
    nurbs::Curve c = nurbs::ReadCurveJson(st->curve);
    std::string changed;
    for (size_t i = 0; i < st->moves.size(); i += 4) {
      int index = 0;
      Eigen::Vector3d delta;
      try {
        size_t used = 0;
        index = std::stoi(st->moves[i], &used);
        if (used != st->moves[i].size()) throw std::invalid_argument("index");
        for (int a = 0; a < 3; ++a) {
          delta[a] = std::stod(st->moves[i + 1 + a], &used);
          if (used != st->moves[i + 1 + a].size()) throw std::invalid_argument("delta");
        }
      } catch (const std::exception&) {
        throw UsageError(fmt::format("--move {} {} {} {}: expected an integer and three numbers",
                                     st->moves[i], st->moves[i + 1], st->moves[i + 2],
                                     st->moves[i + 3]));
      }
      if (!delta.allFinite()) throw UsageError("--move: the displacement must be finite");
      if (index < 0 || index >= c.num_control_points()) {
        Fail("{}: control point {} does not exist (the curve has {}, numbered from 0)", st->curve,
             index, c.num_control_points());
      }
      c.MoveControlPoint(index, delta);
      const auto [a, b] = c.InfluenceInterval(index);
      changed += fmt::format("{}P{} moved by {:.4g} m (u in [{:.4g}, {:.4g}])",
                             changed.empty() ? "" : "; ", index, delta.norm(), a, b);
    }
    nurbs::WriteCurveJson(st->output, c);
    fmt::print("{} -> {}\n", changed, st->output);
  });
}

void AddInfo(CLI::App* group) {
  auto curve = std::make_shared<std::string>();
  CLI::App* cmd = group->add_subcommand("info", "degree, control points, knots, length, curvature");
  SetExamples(cmd, {"pbdvr nurbs fit datasets/kinesthetic-3d/3D-pick-box.csv --rate-hz 97 --method "
                    "errbound --tolerance 0.01 -o box.json",
                    "pbdvr nurbs info box.json"});
  cmd->add_option("curve", *curve, "curve JSON")->required();
  cmd->callback([curve] {
    const nurbs::Curve c = nurbs::ReadCurveJson(*curve);
    std::string knots;
    for (double u : c.knots()) knots += (knots.empty() ? "" : " ") + FormatNumber(u);
    fmt::print("{}\n", *curve);
    fmt::print("degree            {}\n", c.degree());
    fmt::print("control points    {}{}\n", c.num_control_points(),
               c.is_rational() ? " (rational)" : "");
    fmt::print("knots             {} [{}]\n", c.knots().size(), knots);
    fmt::print("domain            [{}, {}]\n", FormatNumber(c.u_min()), FormatNumber(c.u_max()));
    fmt::print("length            {:.6g} m\n", c.Length());
    fmt::print("largest curvature {:.6g} 1/m\n", c.MaxCurvature());
    fmt::print("bending energy    {:.6g} 1/m (integral of curvature^2 ds)\n", c.BendingEnergy());
  });
}

void AddTrajectory(CLI::App& app, Context& ctx) {
  struct State : StageFlags<traj::TrajectoryExportOptions> {
    std::string curve, output, csv, demos, session, curve_frame = "transmitter";
    std::string robot, scene;
    robot::SimulateOptions simulate;
    std::vector<std::string> exports;
    exporter::ControllerExportOptions controller;
    PositionArgs positions;  // how --demos is read
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "trajectory",
      "robot-ready trajectory from a curve: waypoints at a speed with an acceleration limit "
      "(JSON + CSV t,x,y,z,vx,vy,vz)");
  st->Add(st->options, "trajectory");
  st->Alias("trajectory.speed", "speed");
  st->Alias("trajectory.max_accel", "max-accel");
  st->Alias("trajectory.profile", "profile");
  st->Alias("trajectory.sample_period", "sample-period");
  st->Add(st->simulate, "simulate");
  st->Add(st->controller, "controller");
  st->positions.AddTo(*st);
  st->Bind(cmd);
  st->positions.AddFlags(cmd);
  cmd->add_option("curve", st->curve, "curve JSON")->required();
  cmd->add_option("-o,--output", st->output, "trajectory JSON to write")->required();
  cmd->add_option("--csv", st->csv, "waypoints CSV (default: the output with .csv)");
  cmd->add_option("--demos", st->demos,
                  "demonstrations CSV in the curve's frame: report the largest deviation");
  cmd->add_option("--session", st->session,
                  "session whose frames take the curve into --trajectory.frame (e.g. "
                  "world_from_transmitter)");
  cmd->add_option("--curve-frame", st->curve_frame,
                  "frame the curve is expressed in (with --session)");
  cmd->add_option("--robot", st->robot,
                  "also solve the joint trajectory of this robot (puma560, manus, spider, a "
                  "composition such as puma560+barrett, or a model file) and add it with its "
                  "verdict; the joints go to <output>_joints.csv");
  cmd->add_option("--scene", st->scene, "scene JSON for the robot's collision checks")
      ->needs("--robot");
  cmd->add_option("--export", st->exports,
                  "controller programs of the joint trajectory (repeatable): ros2-yaml "
                  "(<output>_ros2.yaml), urscript (<output>.script), csv-joints "
                  "(<output>_joints.csv); checked against the robot's joint limits, speeds and "
                  "accelerations first, and written only when the robot follows the trajectory")
      ->needs("--robot")
      ->check(CLI::IsMember({"ros2-yaml", "urscript", "csv-joints"}));
  SetExamples(cmd,
              {"pbdvr synth ch4-exp1 --seed 1 -o a.db", "pbdvr demos a.db -o demos.csv",
               "pbdvr nurbs fit demos.csv --method errbound --tolerance 0.005 -o curve.json",
               "pbdvr trajectory curve.json --speed 0.1 --max-accel 0.5 -o traj.json",
               "pbdvr trajectory curve.json --robot puma560+parallel_jaw --simulate.base_x_m -0.3 "
               "--simulate.base_z_m -0.2 -o traj_puma.json",
               "pbdvr trajectory curve.json --robot ur5e --export urscript --export ros2-yaml -o "
               "traj_ur5e.json"},
              "With --robot the JSON gains \"robot\" (joint names, t, q, verdict) as `pbdvr "
              "simulate`\nwrites it; a trajectory the robot cannot follow is still written, with a "
              "warning and\nexit status 1 so that scripts notice.");
  cmd->callback([st, &ctx] {
    st->Resolve();
    const nurbs::Curve c = nurbs::ReadCurveJson(st->curve);
    nurbs::Points demo_points;
    if (!st->demos.empty()) {
      InputArgs demos;
      demos.args = {st->demos};
      for (const auto& d : ReadDemoPoints(demos, st->positions)) {
        demo_points.insert(demo_points.end(), d.begin(), d.end());
      }
    }
    std::optional<Eigen::Isometry3d> frame_from_curve;
    if (!st->session.empty()) {
      const session::SessionReader s(st->session);
      frame_from_curve = s.Transform(st->options.frame, st->curve_frame);
      if (!frame_from_curve) {
        Fail("{}: no chain of frames links '{}' to '{}'", st->session, st->options.frame,
             st->curve_frame);
      }
    }
    const traj::RobotTrajectory t = WithSource(st->curve, [&] {
      return traj::ExportTrajectory(st->options, c, demo_points, frame_from_curve);
    });
    if (st->robot.empty()) {
      traj::WriteTrajectoryFiles(t, st->output, st->csv);
      fmt::print("{} -> {}\n", t.summary(), st->output);
      return;
    }
    // The joint trajectory: the robot follows the waypoints exactly as `pbdvr simulate` would.
    const robot::RobotModel model = RobotFromArg(st->robot);
    std::optional<scene::Scene> scene;
    if (!st->scene.empty()) scene = scene::ReadScene(st->scene);
    std::vector<robot::TimedPose> poses;
    for (const auto& w : t.waypoints) {
      robot::TimedPose p;
      p.t_s = w.t_s;
      p.position_m = w.position_m;
      poses.push_back(p);
    }
    const robot::SimulationResult sim =
        robot::SimulateTrajectory(st->simulate, model, poses, scene ? &*scene : nullptr);
    std::vector<exporter::ControllerFormat> formats;
    for (const auto& name : st->exports)
      formats.push_back(exporter::ControllerFormatFromString(name));
    const auto check =
        exporter::WriteControllerPrograms(formats, st->controller, model, sim, st->output);
    if (!check.summary.empty()) fmt::print("{}\n", check.summary);
    AtomicFile joints(traj::TwinPath(st->output, "_joints.csv"));
    joints.stream() << robot::JointsCsv(sim, model);
    traj::WriteTrajectoryFiles(t, st->output, st->csv,
                               Json{{"robot", robot::SimulationToJson(sim, model)}});
    joints.Commit();
    fmt::print("{} -> {}\n{}\n", t.summary(), st->output, sim.summary);
    if (!sim.passed) {
      fmt::print(stderr, "warning: {} cannot follow the trajectory: {}\n", model.name,
                 sim.failing_step);
      ctx.exit_code = 1;
    }
  });
}

}  // namespace

void AddCommands_nurbs(CLI::App& app, Context& ctx) {
  CLI::App* group = GetOrAddGroup(app, "nurbs", "NURBS curves: fit, evaluate, edit, inspect");
  SetExamples(
      group,
      {"pbdvr synth ch4-exp4 --seed 1 -o demos.csv",
       "pbdvr nurbs fit demos.csv --method errbound --degree 3 --tolerance 0.005 -o curve.json",
       "pbdvr nurbs info curve.json", "pbdvr nurbs eval curve.json --samples 50 -o points.csv"});
  group->require_subcommand(1);
  AddFit(group);
  AddEval(group);
  AddEdit(group);
  AddInfo(group);
  AddTrajectory(app, ctx);
}

}  // namespace pbdvr::cli
