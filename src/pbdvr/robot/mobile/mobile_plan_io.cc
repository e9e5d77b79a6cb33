// The files of mobile manipulation (mobile_plan.h): via points CSV in, plan JSON out.

#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/nurbs/curve_io.h"
#include "pbdvr/robot/mobile/mobile_plan.h"

namespace pbdvr::robot {
namespace {

Json Round(double v) { return std::round(v * 1e6) / 1e6; }

Json PoseJson(const BasePose& p) {
  return {{"x", Round(p.x_m)}, {"y", Round(p.y_m)}, {"yaw", Round(p.yaw_rad)}};
}

Json VectorJson(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(Round(v[i]));
  return a;
}

Json NavigationJson(const NavigationPlan& n) {
  Json via = Json::array();
  for (const auto& p : n.via) via.push_back({Round(p.x()), Round(p.y())});
  Json sections = Json::array();
  for (const auto& s : n.replanned) {
    sections.push_back({{"from_m", Round(s.from_m)},
                        {"to_m", Round(s.to_m)},
                        {"planner_states", s.planner_states},
                        {"length_m", Round(s.length_m)}});
  }
  Json poses = Json::array();
  for (const auto& p : n.poses) {
    poses.push_back({{"t", Round(p.t_s)},
                     {"x", Round(p.pose.x_m)},
                     {"y", Round(p.pose.y_m)},
                     {"yaw", Round(p.pose.yaw_rad)}});
  }
  Json j = {{"name", n.name},
            {"via", via},
            {"curve", n.curve.empty() ? Json() : nurbs::CurveToJson(n.curve)},
            {"replanned_sections", sections},
            {"path_length_m", Round(n.path_length_m)},
            {"duration_s", Round(n.duration_s)},
            {"min_clearance_m", Round(n.min_clearance_m)},
            {"max_turn_rate_rad_s", Round(n.max_turn_rate_rad_s)},
            {"stops_to_turn", n.stops},
            {"collision_free", n.collision_free},
            {"message", n.message},
            {"base_poses", poses}};
  if (!n.poses.empty()) j["final_base_pose"] = PoseJson(n.poses.back().pose);
  return j;
}

}  // namespace

std::vector<Eigen::Vector2d> ReadViaCsv(const std::string& path) {
  const CsvTable t = ReadCsv(path);
  const int cx = t.RequireColumn("x"), cy = t.RequireColumn("y");
  if (t.header.size() != 2) Fail("{}: via points need exactly the columns x,y", path);
  std::vector<Eigen::Vector2d> via;
  for (size_t r = 0; r < t.num_rows(); ++r) via.emplace_back(t.Number(r, cx), t.Number(r, cy));
  if (via.size() < 2) Fail("{}: needs at least 2 via points, has {}", path, via.size());
  for (size_t r = 1; r < via.size(); ++r) {
    if ((via[r] - via[r - 1]).norm() < 1e-6) {
      t.FailAt(r, cx, "via point repeats the previous one");
    }
  }
  return via;
}

Json MobilePlanToJson(const MobilePlanResult& r, const MobilePlanInput& in,
                      const MobilePlanOptions& o) {
  Json joint_names = Json::array();
  for (const auto& j : in.arm.joints) joint_names.push_back(j.name);
  Json phases = Json::array();
  phases.push_back(NavigationJson(r.approach));
  if (r.has_release) phases.push_back(NavigationJson(r.release));
  Json arm_steps = Json::array();
  for (const auto& s : r.arm_steps) {
    Json q = Json::array();
    for (const auto& v : s.q) q.push_back(VectorJson(v));
    arm_steps.push_back(
        {{"step", s.step},
         {"name", s.name},
         {"phase", s.step <= 8 ? "approach" : "release"},
         {"t_start_s", Round(s.t_start_s)},
         {"duration_s", Round(s.duration_s)},
         {"base_pose", PoseJson(s.base_pose)},
         {"q", q},
         {"tool_end", {Round(s.tool_end_m.x()), Round(s.tool_end_m.y()), Round(s.tool_end_m.z())}},
         {"ok", s.ok},
         {"detail", s.detail}});
  }
  Json steps = Json::array();
  for (const auto& s : r.steps) {
    steps.push_back(
        {{"step", s.step}, {"name", s.name}, {"verdict", s.verdict}, {"detail", s.detail}});
  }
  const MapTable* table = nullptr;
  in.map.FindObject(in.object, &table);
  Json j = {
      {"format", "pbdvr-mobile-plan-1"},
      {"map", in.map.source},
      {"base",
       {{"name", in.base.name},
        {"footprint_radius_m", in.base.footprint_radius_m},
        {"base_from_arm", PoseToJson(in.base.base_from_arm)}}},
      {"arm", in.arm.name},
      {"joint_names", joint_names},
      {"object", in.object},
      {"object_table", table ? table->name : ""},
      {"object_position", {Round(r.object_m.x()), Round(r.object_m.y()), Round(r.object_m.z())}},
      {"speed_m_s", o.speed_m_s},
      {"turn_rate_rad_s", o.turn_rate_rad_s},
      {"sample_spacing_m", o.sample_spacing_m},
      {"random_seed", o.random_seed},
      {"phases", phases},
      {"arm_steps", arm_steps},
      {"steps", steps},
      {"passed", r.passed},
      {"failed_step", r.failed_step},
      {"summary", r.summary}};
  if (r.has_release) {
    j["release_table"] = in.release_table;
    j["release_point"] = {Round(r.release_point_m.x()), Round(r.release_point_m.y()),
                          Round(r.release_point_m.z())};
  }
  return j;
}

}  // namespace pbdvr::robot
