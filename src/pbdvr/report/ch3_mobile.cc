// Chapter 3, mobile manipulation (thesis section 3.2, Algorithm 2, figure 3.6): the Manus on
// the Nomad 200 fetches the blue cube from a table in one room and puts it on a table in the
// other. Data are synthetic (pbdvr synth ch3-mobile: the via points a user clicks, with click
// noise); the plan is `pbdvr mobile plan` on datasets/maps/two_rooms.json.

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/json.h"
#include "pbdvr/report/common.h"
#include "pbdvr/report/experiments.h"
#include "pbdvr/report/thesis_report.h"
#include "pbdvr/robot/arm/kinematics.h"
#include "pbdvr/robot/mobile/floor_map.h"
#include "pbdvr/robot/mobile/mobile_plan.h"

namespace pbdvr::report {
namespace {

// The interpolating NURBS of each phase, densely evaluated (phase,x,y).
void WriteCurves(ThesisReport& report, const std::string& relative,
                 const robot::MobilePlanResult& r) {
  AtomicFile f(report.Path(relative));
  CsvWriter w(f.stream());
  w.Row({"phase", "x", "y"});
  for (const robot::NavigationPlan* n : {&r.approach, &r.release}) {
    if (n->curve.empty()) continue;
    for (int k = 0; k <= 400; ++k) {
      const Eigen::Vector3d p = n->curve.Evaluate(k / 400.0);
      w << n->name << p.x() << p.y(), w.End();
    }
  }
  f.Commit();
}

// The arm's link origins and tool (world frame, by FK on the carried arm) at the last posture
// of each arm step, and at the folded posture before step 5 (step 0): step,name,link,x,y,z.
void WriteArmLinks(ThesisReport& report, const std::string& relative,
                   const robot::MobilePlanResult& r, const robot::MobilePlanInput& in) {
  AtomicFile f(report.Path(relative));
  CsvWriter w(f.stream());
  w.Row({"step", "name", "link", "x", "y", "z"});
  auto write = [&](int step, const std::string& name, const robot::BasePose& pose,
                   const Eigen::VectorXd& q) {
    const Eigen::Isometry3d world_from_arm = robot::WorldFromArmBase(in.base, pose);
    const auto frames = robot::LinkFrames(in.arm, q);
    w << step << name << -1 << world_from_arm.translation().x() << world_from_arm.translation().y()
      << world_from_arm.translation().z(),
        w.End();
    for (size_t k = 0; k < frames.size(); ++k) {
      const Eigen::Vector3d p = world_from_arm * frames[k].translation();
      w << step << name << static_cast<int>(k) << p.x() << p.y() << p.z(), w.End();
    }
  };
  if (!r.arm_steps.empty()) {
    write(0, "folded", r.arm_steps.front().base_pose, in.base.folded_q);
  }
  for (const auto& s : r.arm_steps) write(s.step, s.name, s.base_pose, s.q.back());
  f.Commit();
}

}  // namespace

Chapter Ch3MobileChapter() {
  return {"Chapter 3: mobile manipulation", [](ThesisReport& report) {
            const uint64_t seed = report.options().random_seed;
            const ScratchDir scratch("ch3-mobile", seed);
            GenerateSynthetic("ch3-mobile", seed, scratch.dir().string());

            robot::MobilePlanInput in;
            in.map = robot::ReadFloorMap("two_rooms");
            in.base = robot::LoadMobileBase("nomad200");
            in.arm = robot::LoadRobotModel(in.base.arm_model);
            in.approach_via = robot::ReadViaCsv(scratch.Path("approach_via.csv"));
            in.release_via = robot::ReadViaCsv(scratch.Path("release_via.csv"));
            in.object = "blue_cube";
            in.release_table = "table_a1";
            robot::MobilePlanOptions options;
            options.random_seed = seed;
            const robot::MobilePlanResult r = robot::PlanMobileManipulation(options, in);

            const std::string dir = "ch3_mobile/";
            Json plan = robot::MobilePlanToJson(r, in, options);
            plan["map"] = "datasets/maps/two_rooms.json";  // not the absolute source path
            WriteFileAtomic(report.Path(dir + "plan.json"), plan.dump(1) + "\n");
            std::filesystem::copy_file(scratch.Path("approach_via.csv"),
                                       report.Path(dir + "approach_via.csv"),
                                       std::filesystem::copy_options::overwrite_existing);
            std::filesystem::copy_file(scratch.Path("release_via.csv"),
                                       report.Path(dir + "release_via.csv"),
                                       std::filesystem::copy_options::overwrite_existing);
            WriteCurves(report, dir + "figure_3_6_curves.csv", r);
            WriteArmLinks(report, dir + "figure_3_8_arm.csv", r, in);

            Table steps;
            steps.caption =
                "Algorithm 2: demonstration and simulation of a mobile manipulation "
                "task, one verdict per step";
            steps.columns = {"step", "Algorithm 2", "verdict", "detail"};
            for (const auto& s : r.steps) {
              steps.AddRow({std::to_string(s.step), s.name, s.verdict, s.detail});
            }
            steps.note = fmt::format(
                "Synthetic: via points from pbdvr synth ch3-mobile (seed {}, click noise 3 cm), "
                "planned by pbdvr mobile plan on datasets/maps/two_rooms.json; the Manus arm "
                "(approximate DH table) on the Nomad 200. Steps 1-3 are the user's input, "
                "checked for validity.",
                seed);
            report.WriteTable(dir + "algorithm_2", steps);

            const std::string map_path = RepositoryFile("datasets/maps/two_rooms.json");
            const bool fig =
                report.DrawFigure("fig_3_6.py", {map_path, report.Path(dir + "plan.json"),
                                                 report.Path(dir + "figure_3_6_curves.csv"),
                                                 report.Path(dir + "figure_3_6.png")});
            const std::string source = SyntheticSource("ch3-mobile", seed);
            const std::string note = fmt::format(
                "approach {:.2f} m ({} replanned section(s)), release {:.2f} m ({} replanned), "
                "{} of 12 steps pass",
                r.approach.path_length_m, r.approach.replanned.size(), r.release.path_length_m,
                r.release.replanned.size(),
                std::count_if(r.steps.begin(), r.steps.end(),
                              [](const auto& s) { return s.verdict == "pass"; }));
            report.Record({"figure 3.6", "Trajectory specification for a mobile manipulation task",
                           true, dir + (fig ? "figure_3_6.png" : "plan.json"), source, note});

            const bool fig8 = report.DrawFigure(
                "fig_3_6.py",
                {"simulation", map_path, report.Path(dir + "plan.json"),
                 report.Path(dir + "figure_3_8_arm.csv"), report.Path(dir + "figure_3_8.png")});
            report.Record({"figure 3.8", "Simulation environment for a mobile manipulation task",
                           true, dir + (fig8 ? "figure_3_8.png" : "plan.json"), source,
                           "top view of the simulated mission and side views of the Manus on "
                           "the Nomad (folded, reaching the cube, releasing it); a 2D drawing "
                           "of the simulation, not the thesis's 3D rendering"});
            std::string page = fmt::format(
                "# Chapter 3: mobile manipulation (section 3.2, Algorithm 2)\n\n"
                "The Manus arm on the Nomad 200 base fetches the blue cube from table_b1 in "
                "room B and releases it on table_a1 in room A (datasets/maps/two_rooms.json, a "
                "smaller stand-in for the department ground floor). **Synthetic data**: the via "
                "points are the clicks a user would make on the top view, with 3 cm click "
                "noise (`pbdvr synth ch3-mobile -o DIR --seed {}`); the plan is\n\n"
                "    pbdvr mobile plan --map two_rooms --via DIR/approach_via.csv "
                "--object blue_cube \\\n"
                "        --release-via DIR/release_via.csv --release-table table_a1 -o "
                "plan.json\n\n"
                "Figure 3.6 (left: approach, right: release): walls, tables, the clicked via "
                "points, the NURBS through them (dashed), the path the base follows (solid; "
                "OMPL Reeds-Shepp/RRT-Connect where the NURBS would hit a wall or a table), "
                "the 0.5 m footprint at a few poses, the final pose facing the object. {}.\n\n"
                "![figure 3.6](figure_3_6.png)\n\n"
                "Algorithm 2 step by step ([table]({})): {}\n\n"
                "Figure 3.8 (the simulation), drawn in 2D from the plan: the base's footprint "
                "along the whole mission (colour: time) with the tool's position at each arm "
                "step, and side views of the Manus on the Nomad (folded for travel, at the grasp "
                "of the cube, at the release), its links by forward kinematics of the carried "
                "arm ([figure_3_8_arm.csv](figure_3_8_arm.csv)).\n\n"
                "![figure 3.8](figure_3_8.png)\n\n"
                "Not regenerated: figure 3.7 (images of the virtual demonstration). The "
                "demonstration exists as a synthetic session (demo.session of the generator), "
                "not rendered.\n",
                seed, note, "algorithm_2.md", r.summary);
            report.WritePage(dir + "README.md", page);
          }};
}

}  // namespace pbdvr::report
