// The CSV and JSON of a program simulation (program_sim.h): steps.csv and verdict.json.

#include "pbdvr/robot/sim/program_sim.h"

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/json.h"

namespace pbdvr::robot {

std::string StepsCsv(const ProgramSimulationResult& r) {
  std::ostringstream ss;
  CsvWriter w(ss);
  w.Row({"task", "step", "op", "arg", "t_start", "t_end", "waypoints", "carried_clearance_m",
         "arm_clearance_m", "passed", "problem"});
  auto number = [](double v) {
    return std::isfinite(v) ? fmt::format("{:.5f}", v) : std::string();
  };
  for (const auto& v : r.steps) {
    const std::string op = v.text.substr(0, v.text.find('('));
    const auto open = v.text.find('(');
    const std::string arg =
        open == std::string::npos ? "" : v.text.substr(open + 1, v.text.size() - open - 2);
    w.Row({std::to_string(v.task), std::to_string(v.step), op, arg,
           fmt::format("{:.3f}", v.t_start_s), fmt::format("{:.3f}", v.t_end_s),
           std::to_string(v.end_waypoint - v.first_waypoint), number(v.carried_clearance_m),
           number(v.arm_clearance_m), v.passed() ? "1" : "0", v.problem});
  }
  return ss.str();
}

Json ProgramVerdictJson(const ProgramSimulationResult& r) {
  Json steps = Json::array();
  auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  for (const auto& v : r.steps) {
    steps.push_back({{"task", v.task},
                     {"step", v.step},
                     {"basic_task", v.text},
                     {"t_start", v.t_start_s},
                     {"t_end", v.t_end_s},
                     {"carried_clearance_m", number(v.carried_clearance_m)},
                     {"arm_clearance_m", number(v.arm_clearance_m)},
                     {"passed", v.passed()},
                     {"problem", v.problem}});
  }
  Json final_poses = Json::object();
  for (const auto& [name, pose] : r.final_poses) final_poses[name] = PoseToJson(pose);
  return Json{{"kind", "task-program"},
              {"robot", r.model.name},
              {"world_from_base", PoseToJson(r.world_from_base)},
              {"passed", r.passed},
              {"failing_step", r.failing_step},
              {"summary", r.summary},
              {"max_position_error_m", r.motion.max_position_error_m},
              {"steps", steps},
              {"final_poses", final_poses}};
}

}  // namespace pbdvr::robot
