// The JSON of the collision repair (repair.h): reading a trajectory file, writing the repaired one.

#include "pbdvr/robot/repair/repair.h"

#include <cmath>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/nurbs/curve_io.h"

namespace pbdvr::robot {

nurbs::Curve TrajectoryCurve(const Json& j, const std::string& source) {
  return nurbs::CurveFromJson(JsonRequire(j, "curve", source), source + ": curve");
}

traj::TrajectoryExportOptions TrajectoryTiming(const Json& j, const std::string& source) {
  traj::TrajectoryExportOptions t;
  t.speed_m_s = JsonNumber(j, "speed_m_s", source);
  t.max_accel_m_s2 = JsonNumber(j, "max_accel_m_s2", source);
  if (j.contains("profile") && j["profile"].is_string()) t.profile = j["profile"];
  if (j.contains("frame") && j["frame"].is_string()) t.frame = j["frame"];
  const Json& w = JsonRequire(j, "waypoints", source);
  if (w.is_array() && w.size() >= 2) {
    const double dt = JsonNumber(w[1], "t", source + ": waypoints[1]") -
                      JsonNumber(w[0], "t", source + ": waypoints[0]");
    if (dt > 0 && std::isfinite(dt)) t.sample_period_s = dt;
  }
  if (const auto why = t.Check(); !why.empty()) Fail("{}: {}", source, why);
  return t;
}

Json RepairedTrajectoryJson(const RepairResult& r, const RepairOptions& options) {
  Json j = traj::TrajectoryToJson(r.trajectory);
  Json sections = Json::array();
  for (const auto& s : r.sections) {
    Json path = Json::array();
    for (const auto& p : s.path_m) path.push_back({p.x(), p.y(), p.z()});
    sections.push_back({{"u_start", s.u_start},
                        {"u_end", s.u_end},
                        {"start", {s.start_m.x(), s.start_m.y(), s.start_m.z()}},
                        {"end", {s.end_m.x(), s.end_m.y(), s.end_m.z()}},
                        {"length_before_m", s.length_before_m},
                        {"length_after_m", s.length_after_m},
                        {"plan_margin_m", s.plan_margin_m},
                        {"attempts", s.attempts},
                        {"path", path}});
  }
  j["repair"] = {
      {"status", ToString(r.status)},
      {"message", r.message},
      {"planner",
       "OMPL RRT-Connect, Cartesian R^3 tool point, seeded PathSimplifier + greedy shortcut"},
      {"random_seed", options.random_seed},
      {"tool_radius_m", options.tool_radius_m},
      {"clearance_m", options.clearance_m},
      {"min_clearance_before_m", r.min_clearance_before_m},
      {"min_clearance_after_m", r.min_clearance_after_m},
      {"sections", sections}};
  return j;
}

}  // namespace pbdvr::robot
