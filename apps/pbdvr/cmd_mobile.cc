// pbdvr mobile plan: mobile manipulation (thesis 3.2, Algorithm 2) with the Manus on the
// Nomad 200 in a floor-plan map.

#include <memory>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "cli_options.h"
#include "cli_robots.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/robot/mobile/floor_map.h"
#include "pbdvr/robot/mobile/mobile_plan.h"

namespace pbdvr::cli {

void AddCommands_mobile(CLI::App& app, Context& ctx) {
  CLI::App* group = GetOrAddGroup(
      app, "mobile", "Mobile manipulation: the Manus arm on the Nomad 200 base (thesis 3.2)");
  SetExamples(group,
              {"pbdvr synth ch3-mobile -o mobile",
               "pbdvr mobile plan --map two_rooms --via mobile/approach_via.csv --object blue_cube "
               "-o approach.json"},
              "(The approach phase only; `pbdvr mobile plan --help` adds the release.)");
  auto* cmd = group->add_subcommand(
      "plan",
      "Plan Algorithm 2 of thesis 3.2: the base follows a NURBS through the via points (equal "
      "arc-length samples, constant speed, OMPL Reeds-Shepp replanning where it collides) to a "
      "pose "
      "at the table edge facing the object; the arm folds out, reaches the object by IK, "
      "grasps, folds in; then the same towards the release table. Exit 0 on pass, 1 naming the "
      "failing step");
  SetExamples(cmd,
              {"pbdvr synth ch3-mobile -o mobile",
               "pbdvr mobile plan --map two_rooms --via mobile/approach_via.csv --object blue_cube "
               "--release-via mobile/release_via.csv --release-table table_a1 -o mobile/plan.json"},
              "",
              "Via CSV: header x,y (m, world frame); the first approach point is the start "
              "position.\nWrites plan.json (format in datasets/README.md \"Mobile plans\"); a "
              "failed plan writes\nnothing unless --write-failed.");
  struct State : StageFlags<robot::MobilePlanOptions> {
    std::string map, via, object, release_via, release_table, release_region, out;
    std::string base = "nomad200";
    bool write_failed = false;
  };
  auto st = std::make_shared<State>();
  cmd->add_option("--map", st->map, "floor-plan map JSON, or a bundled map name (two_rooms)")
      ->required();
  cmd->add_option("--via", st->via, "approach via points CSV (x,y)")->required();
  cmd->add_option("--object", st->object, "object to grasp (on a table of the map)")->required();
  cmd->add_option("--release-via", st->release_via, "release via points CSV (x,y)");
  cmd->add_option("--release-table", st->release_table, "table to release the object on");
  cmd->add_option("--release-region", st->release_region,
                  "region of the map whose table receives the object (instead of --release-table)");
  cmd->add_option("--base", st->base, "mobile base model (nomad200) or file");
  cmd->add_flag("--write-failed", st->write_failed, "write plan.json also when the plan fails");
  cmd->add_option("-o,--output", st->out, "plan JSON to write")->required();
  st->Bind(cmd, "mobile");
  cmd->callback([st, &ctx] {
    st->Resolve();
    if (!st->release_table.empty() && !st->release_region.empty()) {
      throw UsageError("give --release-table or --release-region, not both");
    }
    const bool release = !st->release_via.empty();
    if (release != (!st->release_table.empty() || !st->release_region.empty())) {
      throw UsageError("--release-via needs --release-table or --release-region, and back");
    }
    robot::MobilePlanInput in;
    in.map = robot::ReadFloorMap(st->map);
    in.base = MobileBaseFromArg(st->base);
    RequireValid(robot::CheckSpeedsForBase(st->options, in.base));
    in.arm = robot::LoadRobotModel(in.base.arm_model);
    in.approach_via = robot::ReadViaCsv(st->via);
    in.approach_via_source = st->via;
    in.object = st->object;
    if (release) {
      in.release_via = robot::ReadViaCsv(st->release_via);
      in.release_via_source = st->release_via;
      in.release_table = st->release_table.empty() ? in.map.TableInRegion(st->release_region).name
                                                   : st->release_table;
    }
    const robot::MobilePlanResult result = robot::PlanMobileManipulation(st->options, in);
    if (!result.passed && !st->write_failed) throw Error(result.summary);
    Json plan = robot::MobilePlanToJson(result, in, st->options);
    plan["command"] = ctx.argv_line;
    WriteJsonFile(st->out, plan);
    fmt::print("{}\n", result.summary);
    if (!result.passed) ctx.exit_code = 1;
  });
}

}  // namespace pbdvr::cli
