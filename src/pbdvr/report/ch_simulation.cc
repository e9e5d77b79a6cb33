// The preview before execution (thesis 3.1.4, 4.4, 5.4.2) in the report: the learned
// trajectories of chapter 4 followed by the Puma 560 (figure 4.14 and, for experiments 1 and 2,
// figures 4.5 and 4.9), the collision of experiment 3 repaired by replanning (the thesis edited
// it by hand, figure 4.11), and the task programs of the chapter-3 experiments run on the Puma.
// Every number is computed from synthetic demonstrations (pbdvr synth, seeds as stated).
//
// Robot and placement. The Puma 560 (Corke's DH table) with a 15 cm on-off gripper (a capsule
// along the flange z; the bare-arm gripper of robot/sim/program_sim.h). Chapter-4 workspaces
// (datasets/scenes/ch4-exp1.json, ch4-exp3.json, ch4-exp4.json) have the table plane at z = 0:
// the base stands 0.2 m below it, beside the table (experiments 1-3: at (-0.3, 0) facing +x;
// experiment 4: at (0.3, -0.45) facing +y), where the tool reaches every route with the tool
// pointing down. Chapter-3 workspaces (datasets/scenes/ch3-*.json) use ThesisBasePlacement().

#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/random.h"
#include "pbdvr/grasp/pregrasp.h"
#include "pbdvr/nurbs/demo_fit.h"
#include "pbdvr/report/common.h"
#include "pbdvr/report/experiments.h"
#include "pbdvr/report/thesis_report.h"
#include "pbdvr/robot/arm/kinematics.h"
#include "pbdvr/robot/repair/repair.h"
#include "pbdvr/robot/sim/program_sim.h"
#include "pbdvr/robot/sim/simulate.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/ch4_learning.h"
#include "pbdvr/synth/registry.h"
#include "pbdvr/task/demonstration.h"
#include "pbdvr/task/program.h"
#include "pbdvr/task/recognition.h"
#include "pbdvr/traj/learn.h"

namespace pbdvr::report {
namespace {

namespace fs = std::filesystem;
const std::string kDir = "simulation/";
constexpr double kGripperLengthM = 0.15;
constexpr double kToolRadiusM = 0.03;  // the carried object as a sphere (repair, clearances)

robot::RobotModel PumaWithGripper() {
  robot::RobotModel m = robot::LoadRobotModel("puma560");
  m.flange_from_tool.translation().z() += kGripperLengthM;
  m.name = "puma560 + 15 cm gripper";
  return m;
}

robot::SimulateOptions Placement(double x, double y, double z, double yaw_deg) {
  robot::SimulateOptions o;
  o.base_x_m = x;
  o.base_y_m = y;
  o.base_z_m = z;
  o.base_yaw_deg = yaw_deg;
  return o;
}

// CSVs for scripts/fig_simulation.py.
struct FigureData {
  std::ostringstream objects, curves, arms;
  CsvWriter o{objects}, c{curves}, a{arms};
  FigureData() {
    o.Row({"name", "shape", "colour", "cx", "cy", "cz", "sx", "sy", "sz", "yaw"});
    c.Row({"label", "x", "y", "z"});
    a.Row({"label", "index", "x", "y", "z"});
  }
  void Scene(const scene::Scene& s) {
    for (const auto& obj : s.objects) {
      const Eigen::Vector3d t = obj.world_from_object.translation();
      o << obj.name << std::string(scene::ShapeName(obj.shape)) << obj.colour << t.x() << t.y()
        << t.z() << obj.size_m.x() << obj.size_m.y() << obj.size_m.z()
        << scene::Yaw(obj.world_from_object);
      o.End();
    }
  }
  void Curve(const std::string& label, const std::vector<Eigen::Vector3d>& points) {
    for (const auto& p : points) {
      c << label << p.x() << p.y() << p.z();
      c.End();
    }
  }
  void Arm(const std::string& label, const robot::RobotModel& m,
           const Eigen::Isometry3d& world_from_base, const Eigen::VectorXd& q) {
    std::vector<Eigen::Vector3d> pts{world_from_base.translation()};
    for (const auto& f : robot::LinkFrames(m, q)) pts.push_back(world_from_base * f.translation());
    for (size_t k = 0; k < pts.size(); ++k) {
      a << label << k << pts[k].x() << pts[k].y() << pts[k].z();
      a.End();
    }
  }
  bool Draw(ThesisReport& report, const std::string& stem, const std::string& title) {
    WriteFileAtomic(report.Path(stem + "_objects.csv"), objects.str());
    WriteFileAtomic(report.Path(stem + "_curves.csv"), curves.str());
    WriteFileAtomic(report.Path(stem + "_arms.csv"), arms.str());
    return report.DrawFigure(
        "fig_simulation.py",
        {"scene3d", report.Path(stem + "_objects.csv"), report.Path(stem + "_curves.csv"),
         report.Path(stem + "_arms.csv"), report.Path(stem + ".png"), title});
  }
};

std::vector<robot::TimedPose> Poses(const traj::RobotTrajectory& t) {
  std::vector<robot::TimedPose> w;
  for (const auto& p : t.waypoints) w.push_back({p.t_s, p.position_m, std::nullopt});
  return w;
}

// The preview's timing: the cruise speed and acceleration of the chapter-4 experiments' own
// [trajectory] sections (experiments/ch4-exp*.toml), one profile for all, and a waypoint every
// 50 ms (5 mm at cruise speed), where every waypoint costs an IK solve and a collision check.
traj::TrajectoryExportOptions PreviewTiming() {
  traj::TrajectoryExportOptions t;
  t.speed_m_s = 0.1;
  t.max_accel_m_s2 = 0.5;
  t.sample_period_s = 0.05;
  return t;
}

// One row of a trajectory verdict table.
struct Followed {
  std::string label;
  traj::RobotTrajectory trajectory;
  robot::SimulationResult sim;
  double tool_clearance_m = 0.0;
};

Followed Follow(const std::string& label, const nurbs::Curve& curve, const robot::RobotModel& m,
                const robot::SimulateOptions& placement, const scene::Scene& s) {
  Followed f;
  f.label = label;
  f.trajectory = traj::ExportTrajectory(PreviewTiming(), curve);
  f.sim = robot::SimulateTrajectory(placement, m, Poses(f.trajectory), &s);
  f.tool_clearance_m = 1e9;
  for (const auto& w : f.trajectory.waypoints) {
    f.tool_clearance_m =
        std::min(f.tool_clearance_m, robot::ToolSphereClearance(s, w.position_m, kToolRadiusM));
  }
  return f;
}

Table VerdictTable(const std::string& caption, const std::vector<Followed>& rows,
                   const std::string& note) {
  Table t;
  t.caption = caption;
  t.columns = {"trajectory",          "waypoints",         "reachable",
               "within limits",       "joint speeds",      "arm collision-free",
               "tool clearance (mm)", "max IK error (mm)", "verdict"};
  for (const auto& r : rows) {
    size_t unreachable = 0, limits = 0, speed = 0, hits = 0;
    for (const auto& s : r.sim.steps) {
      unreachable += s.reachable ? 0 : 1;
      limits += s.within_limits ? 0 : 1;
      speed += s.velocity_ok ? 0 : 1;
      hits += s.collision_free ? 0 : 1;
    }
    auto count = [&](size_t bad) {
      return bad == 0 ? std::string("yes") : fmt::format("no ({} waypoints)", bad);
    };
    t.AddRow({r.label, std::to_string(r.sim.steps.size()), count(unreachable), count(limits),
              count(speed), count(hits), Fixed(1e3 * r.tool_clearance_m, 1),
              Fixed(1e3 * r.sim.max_position_error_m, 3),
              r.sim.passed ? "pass" : "FAIL: " + r.sim.failing_step});
  }
  t.note = note;
  return t;
}

void WriteJoints(ThesisReport& report, const std::string& stem, const robot::SimulationResult& r,
                 const robot::RobotModel& m) {
  WriteFileAtomic(report.Path(stem + "_joints.csv"), robot::JointsCsv(r, m));
  Json v = robot::SimulationToJson(r, m);
  v.erase("q");
  v.erase("t");
  WriteJsonFile(report.Path(stem + "_verdict.json"), v);
}

// Arm skeletons at the start, the thirds and the end of a trajectory.
void ArmsAlong(FigureData& fig, const std::string& label, const Followed& f,
               const robot::RobotModel& m, const robot::SimulateOptions& placement) {
  const size_t n = f.sim.q.size();
  for (size_t k : {size_t{0}, n / 3, 2 * n / 3, n - 1}) {
    fig.Arm(fmt::format("{} t={:.1f} s", label, f.sim.t_s[k]), m, placement.WorldFromBase(),
            f.sim.q[k]);
  }
}

std::vector<Eigen::Vector3d> Samples(const nurbs::Curve& c, int n = 300) {
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i <= n; ++i)
    out.push_back(c.Evaluate(c.u_min() + (c.u_max() - c.u_min()) * i / n));
  return out;
}

// The fit of `demos`' points with an experiment's settings (ExperimentFit).
nurbs::FitResult FitDemos(const nurbs::DemoFitOptions& options,
                          const std::vector<session::Demonstration>& demos) {
  std::vector<nurbs::Points> pts;
  for (const auto& d : demos) pts.push_back(d.position_m);
  return nurbs::FitDemonstrations(options, pts);
}

const std::string kPumaNote =
    "Robot: Puma 560 (Corke's DH table and limits) with a 15 cm on-off gripper, tool pointing "
    "down; IK from waypoint to waypoint (damped least squares). Tool clearance: a 3 cm sphere "
    "around the tool point (the carried object) to the nearest obstacle (the table excepted). ";

void Chapter4(ThesisReport& report, const ScratchDir& scratch, std::string& page) {
  const uint64_t seed = report.options().random_seed;
  const robot::RobotModel puma = PumaWithGripper();

  // Experiment 4 (figure 4.14): the three learned trajectories, learned as ch4_learning.cc does.
  {
    traj::LearnOptions options = ExperimentLearn("ch4-exp4", "learn ");
    options.clustering.random_seed = seed;
    options.ApplySeed();
    const traj::LearnResult learned = traj::RunLearn(options, synth::Ch4Exp4Demos(seed));
    const scene::Scene s = RepositoryScene("ch4-exp4");
    const robot::SimulateOptions placement = Placement(0.3, -0.45, -0.2, 90);
    FigureData fig;
    fig.Scene(s);
    std::vector<Followed> rows;
    for (const auto& t : learned.trajectories) {
      if (!t.fitted) continue;
      const std::string label = fmt::format("cluster {}", t.cluster);
      rows.push_back(Follow(label, t.fit.curve, puma, placement, s));
      fig.Curve(label, Samples(t.fit.curve));
      ArmsAlong(fig, label, rows.back(), puma, placement);
      WriteJoints(report, kDir + fmt::format("figure_4_14_cluster_{}", t.cluster), rows.back().sim,
                  puma);
    }
    const Table t = VerdictTable(
        "Figure 4.14: the Puma 560 following the learned trajectories of experiment 4", rows,
        kPumaNote + SyntheticSource("ch4-exp4", seed) +
            "; base at (0.3, -0.45, -0.2) m facing +y (beside the table, 0.2 m below its plane). "
            "The thesis shows the simulation without numbers.");
    report.WriteTable(kDir + "figure_4_14_verdicts", t);
    const bool drawn = fig.Draw(report, kDir + "figure_4_14",
                                "Figure 4.14: Puma 560 following the learned "
                                "trajectories of experiment 4 (synthetic)");
    int passed = 0;
    for (const auto& r : rows) passed += r.sim.passed ? 1 : 0;
    report.Record(
        {"figure 4.14", "Simulation environment for experiment 4", true,
         kDir + (drawn ? "figure_4_14.png" : "figure_4_14_verdicts.md"),
         SyntheticSource("ch4-exp4", seed),
         fmt::format("{} of {} learned trajectories pass on the Puma 560", passed, rows.size())});
    page += "## Figure 4.14: experiment 4 on the Puma 560\n\n" + t.ToMarkdown() +
            "\n![figure 4.14](figure_4_14.png)\n\n";
  }

  // Experiments 1 and 2 (figures 4.5 and 4.9).
  const robot::SimulateOptions side = Placement(-0.3, 0.0, -0.2, 0);
  {
    GenerateSynthetic("ch4-exp1", seed, scratch.Path("exp1.db"));
    const auto demos = session::LoadDemonstrations({scratch.Path("exp1.db")});
    const nurbs::FitResult fit = FitDemos(ExperimentFit("ch4-exp1", "nurbs fit"), demos);
    const scene::Scene s = RepositoryScene("ch4-exp1");
    const Followed f = Follow(
        fmt::format("experiment 1 (least squares, {} control points)", fit.num_control_points),
        fit.curve, puma, side, s);
    FigureData fig;
    fig.Scene(s);
    fig.Curve("learned", Samples(fit.curve));
    ArmsAlong(fig, "puma", f, puma, side);
    WriteJoints(report, kDir + "figure_4_5", f.sim, puma);
    const Table t = VerdictTable(
        "Figure 4.5: task simulation for experiment 1", {f},
        kPumaNote + SyntheticSource("ch4-exp1", seed) + "; base at (-0.3, 0, -0.2) m facing +x.");
    report.WriteTable(kDir + "figure_4_5_verdicts", t);
    const bool drawn = fig.Draw(report, kDir + "figure_4_5",
                                "Figure 4.5: task simulation for experiment 1 (synthetic)");
    report.Record({"figure 4.5", "Task simulation for experiment 1", true,
                   kDir + (drawn ? "figure_4_5.png" : "figure_4_5_verdicts.md"),
                   SyntheticSource("ch4-exp1", seed),
                   f.sim.passed ? "passes on the Puma 560" : "FAILS: " + f.sim.failing_step});
    page += "## Figure 4.5: experiment 1 on the Puma 560\n\n" + t.ToMarkdown() +
            "\n![figure 4.5](figure_4_5.png)\n\n";
  }
  {
    GenerateSynthetic("ch4-exp2", seed, scratch.Path("exp2"));
    const auto dense = session::LoadDemonstrations({scratch.Path("exp2/dense.csv")});
    const nurbs::DemoFitOptions eb = ExperimentFit("ch4-exp2", "-o {out}/errbound_dense.json");
    const nurbs::FitResult fit = FitDemos(eb, dense);
    const scene::Scene s = RepositoryScene("ch4-exp1");  // "similar to that of experiment 1"
    const Followed f =
        Follow(fmt::format("experiment 2 (global approximation, E = {} m)", eb.tolerance_m),
               fit.curve, puma, side, s);
    FigureData fig;
    fig.Scene(s);
    fig.Curve("learned", Samples(fit.curve));
    ArmsAlong(fig, "puma", f, puma, side);
    WriteJoints(report, kDir + "figure_4_9", f.sim, puma);
    const Table t =
        VerdictTable("Figure 4.9: simulation for experiment 2 (global approximation)", {f},
                     kPumaNote + SyntheticSource("ch4-exp2", seed) +
                         "; dense data; base at (-0.3, 0, -0.2) m facing +x.");
    report.WriteTable(kDir + "figure_4_9_verdicts", t);
    const bool drawn = fig.Draw(report, kDir + "figure_4_9",
                                "Figure 4.9: experiment 2, global approximation (synthetic)");
    report.Record({"figure 4.9", "Simulation environment for experiment 2 (global approximation)",
                   true, kDir + (drawn ? "figure_4_9.png" : "figure_4_9_verdicts.md"),
                   SyntheticSource("ch4-exp2", seed),
                   f.sim.passed ? "passes on the Puma 560" : "FAILS: " + f.sim.failing_step});
    page += "## Figure 4.9: experiment 2 on the Puma 560\n\n" + t.ToMarkdown() +
            "\n![figure 4.9](figure_4_9.png)\n\n";
  }

  // Experiment 3: the demonstration through the box, repaired by replanning.
  {
    GenerateSynthetic("ch4-exp3", seed, scratch.Path("exp3"));
    const auto demos = session::LoadDemonstrations({scratch.Path("exp3/demo.csv")});
    const nurbs::FitResult fit = FitDemos(ExperimentFit("ch4-exp3", "nurbs fit"), demos);
    const scene::Scene s = RepositoryScene("ch4-exp3");
    robot::RepairOptions options;
    options.tool_radius_m = kToolRadiusM;
    options.random_seed = seed;
    const robot::RepairResult repaired =
        robot::RepairTrajectory(options, side, puma, fit.curve, PreviewTiming(), s);
    const Followed before = Follow(
        fmt::format("demonstrated (least squares, {} control points)", fit.num_control_points),
        fit.curve, puma, side, s);
    std::vector<Followed> rows{before};
    FigureData fig;
    fig.Scene(s);
    fig.Curve("demonstrated", Samples(fit.curve));
    std::string note;
    if (repaired.status == robot::RepairStatus::kRepaired) {
      rows.push_back(
          Follow("repaired (RRT-Connect + NURBS splice)", repaired.curve, puma, side, s));
      fig.Curve("repaired", Samples(repaired.curve));
      ArmsAlong(fig, "puma", rows.back(), puma, side);
      WriteJoints(report, kDir + "ch4_exp3_repaired", rows.back().sim, puma);
      WriteJsonFile(report.Path(kDir + "ch4_exp3_repaired_trajectory.json"),
                    robot::RepairedTrajectoryJson(repaired, options));
      const auto& sec = repaired.sections.front();
      note = fmt::format(
          "{}; {} section(s); u in [{:.3f}, {:.3f}] replaced ({:.3f} m of path by {:.3f} m); "
          "tool clearance {:.1f} -> {:.1f} mm",
          repaired.status == robot::RepairStatus::kRepaired ? "repaired" : "not repaired",
          repaired.sections.size(), sec.u_start, sec.u_end, sec.length_before_m, sec.length_after_m,
          1e3 * repaired.min_clearance_before_m, 1e3 * repaired.min_clearance_after_m);
    } else {
      note = "NOT repaired: " + repaired.summary;
    }
    WriteJoints(report, kDir + "ch4_exp3_demonstrated", before.sim, puma);
    const Table t = VerdictTable(
        "Experiment 3: the colliding trajectory and its repair", rows,
        kPumaNote + SyntheticSource("ch4-exp3", seed) +
            "; base at (-0.3, 0, -0.2) m facing +x. Repair: OMPL RRT-Connect for the tool point "
            "(3 cm sphere, 5 mm clearance, 2 cm planning margin), greedy shortcut, cubic "
            "interpolation spliced into the curve by knot insertion; the rest of the curve is "
            "the demonstrated one exactly. The thesis moved control points by hand (figure "
            "4.11; see chapter 4, NURBS).");
    report.WriteTable(kDir + "ch4_exp3_repair", t);
    const bool drawn = fig.Draw(report, kDir + "ch4_exp3_repair",
                                "Experiment 3: colliding trajectory and its repair (synthetic)");
    report.Record({"ch4 exp3 repair",
                   "Experiment 3: automatic collision repair (figure 4.11 by hand)", true,
                   kDir + (drawn ? "ch4_exp3_repair.png" : "ch4_exp3_repair.md"),
                   SyntheticSource("ch4-exp3", seed), note});
    page += "## Experiment 3: collision and repair\n\n" + note + ".\n\n" + t.ToMarkdown() +
            "\n![repair](ch4_exp3_repair.png)\n\n";
  }
}

// The program simulation of experiment 1 in the viewer: a `pbdvr simulate` output folder
// (joints.json and verdict.json as the command writes them) and the workspace, the arm shown
// at the first attach.
std::string ViewerProgramFigure(ThesisReport& report, const ScratchDir& scratch,
                                const robot::ProgramSimulationResult& r,
                                const scene::Scene& workspace, const std::string& stem) {
  const std::string sim = scratch.Path("ch3_exp1_sim");
  fs::create_directories(sim);
  WriteJsonFile(sim + "/joints.json", robot::JointsJson(r.motion, r.model));
  WriteJsonFile(sim + "/verdict.json", robot::ProgramVerdictJson(r));
  scene::WriteScene(scratch.Path("ch3_exp1_workspace.json"), workspace);
  ViewerFigure f;
  f.stem = stem + "_viewer";
  f.thesis = "figures 3.8, 4.14";
  f.title = "Experiment 1 program on the Puma 560 with the on-off gripper, at the first attach";
  f.beside = stem + ".png";
  f.inputs = {sim};
  f.scene_path = scratch.Path("ch3_exp1_workspace.json");
  for (const auto& v : r.steps) {
    if (v.text == "AttachObj") {
      f.time_s = v.t_start_s;
      break;
    }
  }
  return report.DrawViewerFigure(std::move(f));
}

void Chapter3(ThesisReport& report, const ScratchDir& scratch, std::string& page) {
  const uint64_t seed = report.options().random_seed;
  const robot::RobotModel puma = robot::LoadRobotModel("puma560");
  Table t;
  t.caption = "Chapter 3 programs (experiments 1-3) run on the Puma 560";
  t.columns = {"experiment",  "robot",     "workspace",    "tasks",
               "basic tasks", "waypoints", "duration (s)", "min carried clearance (mm)",
               "verdict"};
  page += "## Chapter 3: task programs on the Puma 560\n\n";
  for (int e = 1; e <= 3; ++e) {
    const std::string name = fmt::format("ch3-exp{}", e);
    const std::string db = scratch.Path(name + ".db");
    GenerateSynthetic(name, seed, db);
    task::LoadOptions load;
    load.recompute = true;
    load.grasp.snap_fixture = e == 3;  // as ch3_assembly.cc
    const auto loaded = task::LoadDemonstration(db, load);
    const auto rec = task::RecogniseTasks({}, loaded.demo);
    // The shipped scene (the simulation layout for experiment 3), as a user would load it.
    const scene::Scene workspace = RepositoryScene(e == 3 ? "ch3-exp3-sim" : name);
    task::Program program = task::GenerateProgram({}, rec.tasks, rec.issues, workspace);
    program.session = name;
    const robot::TaskProgram tp =
        robot::ReadTaskProgram(task::ProgramToJson(program), name + " program");
    robot::ProgramSimOptions at_thesis_base;
    at_thesis_base.placement = robot::BasePlacement::kThesis;
    const robot::ProgramSimulationResult r =
        robot::SimulateProgram(at_thesis_base, {}, puma, tp, workspace);
    const std::string stem = kDir + fmt::format("ch3_exp{}", e);
    WriteFileAtomic(report.Path(stem + "_steps.csv"), robot::StepsCsv(r));
    WriteFileAtomic(report.Path(stem + "_joints.csv"), robot::JointsCsv(r.motion, r.model));
    WriteJsonFile(report.Path(stem + "_verdict.json"), robot::ProgramVerdictJson(r));
    double carried = 1e9;
    for (const auto& v : r.steps) carried = std::min(carried, v.carried_clearance_m);
    t.AddRow({std::to_string(e), "puma560 + 15 cm gripper", tp.workspace,
              std::to_string(tp.tasks.size()), std::to_string(r.steps.size()),
              std::to_string(r.waypoints.size()), Fixed(r.waypoints.back().t_s, 1),
              Fixed(1e3 * carried, 1), r.passed ? "pass" : "FAIL: " + r.failing_step});
    // The same program with the robot hands of the models module.
    for (const std::string composed : {"puma560+barrett", "puma560+parallel_jaw"}) {
      robot::RobotModel hand_model;
      try {
        hand_model = robot::LoadRobotModel(composed);
      } catch (const Error&) {
        continue;  // not shipped
      }
      const auto rh = robot::SimulateProgram(at_thesis_base, {}, hand_model, tp, workspace);
      double c = 1e9;
      for (const auto& v : rh.steps) c = std::min(c, v.carried_clearance_m);
      t.AddRow({std::to_string(e), composed, tp.workspace, std::to_string(tp.tasks.size()),
                std::to_string(rh.steps.size()), std::to_string(rh.waypoints.size()),
                Fixed(rh.waypoints.back().t_s, 1), Fixed(1e3 * c, 1),
                rh.passed ? "pass" : "FAIL: " + rh.failing_step});
    }
    FigureData fig;
    fig.Scene(workspace);
    std::vector<Eigen::Vector3d> path;
    for (const auto& w : r.waypoints) path.push_back(w.position_m);
    fig.Curve("tool path", path);
    // The arm at every attach.
    for (const auto& v : r.steps) {
      if (v.text != "AttachObj") continue;
      fig.Arm(fmt::format("attach, task {}", v.task), r.model, r.world_from_base,
              r.motion.q[std::max<size_t>(v.first_waypoint, 1) - 1]);
    }
    const bool drawn =
        fig.Draw(report, stem,
                 fmt::format("Experiment {} program on the Puma 560 (synthetic, workspace {})", e,
                             tp.workspace));
    report.Record({fmt::format("ch3 exp {} simulation", e),
                   fmt::format("Experiment {} program simulated on the Puma 560", e), true,
                   stem + (drawn ? ".png" : "_steps.csv"), SyntheticSource(name, seed),
                   r.passed ? fmt::format("pass: {} basic tasks", r.steps.size())
                            : "FAIL: " + r.failing_step});
    page +=
        fmt::format("![experiment {}](ch3_exp{}.png) (steps: ch3_exp{}_steps.csv)\n\n", e, e, e);
    if (e == 1) page += ViewerProgramFigure(report, scratch, r, workspace, stem);
  }
  t.note = fmt::format(
      "{}; programs from `pbdvr tasks` as in the chapter-3 report; robot: Puma 560 with a "
      "15 cm on-off gripper (figures and joint files), and with the Barrett hand and the "
      "parallel-jaw gripper of datasets/robots, at the documented placement (0, 0.5, 0.4) m "
      "facing -y; arm links are checked against the grasped object too, gripper parts are not; "
      "trapezoidal "
      "moves at 0.1 m/s and 0.5 m/s^2, Rot_z at 1 rad/s; the carried object may touch its "
      "support within 2 mm. The thesis simulated its programs before execution without "
      "reporting numbers.",
      SyntheticSource("ch3-exp1..3", seed));
  report.WriteTable(kDir + "ch3_programs", t);
  page += t.ToMarkdown() + "\n";
}

// Figures 5.10 and 5.12: the pregrasp plans of the ch5 demo session followed by the Puma 560
// with the Barrett hand. The plan gives the hand frame (x towards the middle finger, z out of
// the back of the hand) at the tracker receiver; the Barrett TCP's z is the approach direction,
// so world_from_tool = world_from_hand * Rx(pi) (z into the palm, x along the fingers), with the
// tool point at the receiver (the plan's position).
void Chapter5(ThesisReport& report, const ScratchDir& scratch, std::string& page) {
  const uint64_t seed = report.options().random_seed;
  GenerateSynthetic("ch5-grasp", seed, scratch.Path("ch5"));
  const std::string db = scratch.Path("ch5/demo.db");
  robot::RobotModel model;
  try {
    model = robot::LoadRobotModel("puma560+barrett");
  } catch (const Error& e) {
    page += fmt::format("## Figures 5.10, 5.12: not simulated\n\n{}\n\n", e.what());
    return;
  }
  auto objects = session::SessionReader(db).Objects();
  session::ObjectInfo table;
  table.name = "table";
  table.role = "table";
  table.shape = "plane";
  table.size_json = R"({"x":1.0,"y":1.0})";
  table.initial_pose.translation() = Eigen::Vector3d(0.3, 0.0, 0.0);
  objects.push_back(table);
  const scene::Scene s = scene::SceneFromSessionObjects(objects, "ch5 demo session");
  const robot::SimulateOptions placement = Placement(-0.3, 0.0, -0.3, 0);
  page += "## Figures 5.10 and 5.12: pregrasp plans with the Barrett hand\n\n";
  for (int g = 1; g <= 2; ++g) {
    const std::string id = g == 1 ? "figure 5.10" : "figure 5.12";
    const std::string stem = kDir + (g == 1 ? "figure_5_10" : "figure_5_12");
    grasp::PregraspOptions options;
    options.grasp = g;
    options.trajectory.sample_period_s = 0.05;
    const grasp::PregraspPlan plan = grasp::PlanPregrasp(options, db);
    // As `pbdvr simulate plan.json` reads it.
    const std::vector<robot::TimedPose> w =
        robot::ReadPregraspWaypoints(grasp::PregraspPlanToJson(plan), "pregrasp plan");
    std::vector<Eigen::Vector3d> path;
    for (const auto& p : plan.trajectory.waypoints) path.push_back(p.position_m);
    Followed f;
    f.label =
        fmt::format("grasp {} ({}), approach {:.2f} m", g, plan.object, plan.trajectory.length_m);
    f.trajectory = plan.trajectory;
    f.sim = robot::SimulateTrajectory(placement, model, w, &s);
    f.tool_clearance_m = 1e9;
    for (const auto& p : path) {
      f.tool_clearance_m = std::min(f.tool_clearance_m, robot::ToolSphereClearance(s, p, 0.0));
    }
    WriteJoints(report, stem, f.sim, model);
    FigureData fig;
    fig.Scene(s);
    fig.Curve("pregrasp path", path);
    ArmsAlong(fig, "puma", f, model, placement);
    const Table t = VerdictTable(
        fmt::format("{}: pregrasp plan {} on the Puma 560 with the Barrett hand",
                    g == 1 ? "Figure 5.10" : "Figure 5.12", g),
        {f},
        fmt::format("{}; `pbdvr grasp pregrasp` (error-bounded NURBS, E = 5 mm) of grasp {} of "
                    "the demo session; robot puma560+barrett, base at (-0.3, 0, -0.3) m facing "
                    "+x; tool orientation = demonstrated hand orientation turned by pi about "
                    "its x axis, tool point at the tracker receiver; table plane z = 0 assumed "
                    "(the session has none). Tool clearance here: the receiver point to the "
                    "nearest object. Barrett preshape (90% of the demonstrated flexion) not "
                    "simulated: the fingers stay at their model's pose.",
                    SyntheticSource("ch5-grasp", seed), g));
    report.WriteTable(stem + "_verdicts", t);
    const bool drawn =
        fig.Draw(report, stem,
                 fmt::format("{}: pregrasp {} with the Barrett hand on the Puma 560 (synthetic)",
                             g == 1 ? "Figure 5.10" : "Figure 5.12", g));
    report.Record(
        {id,
         g == 1 ? "Pregrasp simulation for experiment 1" : "Pregrasp simulation for experiment 2",
         true, stem + (drawn ? ".png" : "_verdicts.md"), SyntheticSource("ch5-grasp", seed),
         f.sim.passed ? fmt::format("pregrasp of the {} passes on puma560+barrett", plan.object)
                      : "FAILS: " + f.sim.failing_step});
    page += t.ToMarkdown() + fmt::format("\n![{}]({}.png)\n\n", id, stem.substr(kDir.size()));
  }
}

}  // namespace

Chapter ChSimulationChapter() {
  return {"Simulation before execution (thesis 3.1.4, 4.4, 5.4.2)", [](ThesisReport& report) {
            ScratchDir scratch("sim", report.options().random_seed);
            std::string page =
                "# Simulation before execution (thesis 3.1.4, 4.4, 5.4.2)\n\n"
                "`pbdvr simulate` runs the robot-ready outputs of the other chapters on the Puma "
                "560 and checks reachability, joint limits, joint speeds and collisions of the "
                "arm and of the carried object. All data are *synthetic*.\n\n";
            Chapter4(report, scratch, page);
            Chapter3(report, scratch, page);
            Chapter5(report, scratch, page);
            report.WritePage(kDir + "README.md", page);
          }};
}

}  // namespace pbdvr::report
