// Robots in the viewer: a `pbdvr simulate` output folder (the arm's link capsules moved by
// forward kinematics through the simulated joint trajectory, failing waypoints and colliding
// links in red) and a `pbdvr mobile plan` (the floor map, the base driving its path and the
// carried arm through its steps).

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/robot/arm/capsules.h"
#include "pbdvr/robot/arm/kinematics.h"
#include "pbdvr/robot/mobile/floor_map.h"
#include "pbdvr/robot/sim/program_sim.h"
#include "pbdvr/viewer/document_builder.h"
#include "pbdvr/viewer/robot_view.h"

namespace pbdvr::viewer {
namespace fs = std::filesystem;

std::vector<RobotLinkTrack> RobotLinkTracks(const robot::RobotModel& model,
                                            const std::vector<Eigen::Isometry3d>& world_from_base,
                                            const std::vector<Eigen::VectorXd>& q) {
  std::vector<RobotLinkTrack> links;
  for (size_t k = 0; k < q.size(); ++k) {
    const auto capsules = robot::RobotCapsules(model, q[k]);
    if (k == 0) {
      for (const auto& c : capsules)
        links.push_back({c.part, c.radius_m, (c.b_m - c.a_m).norm(), {}});
    }
    for (auto& l : links) {
      const auto it = std::find_if(capsules.begin(), capsules.end(),
                                   [&](const robot::Capsule& c) { return c.part == l.part; });
      if (it == capsules.end())
        Fail("robot {}: part '{}' disappeared at waypoint {}", model.name, l.part, k);
      const auto v =
          PoseVector(SegmentNodePose(world_from_base[k] * it->a_m, world_from_base[k] * it->b_m));
      l.poses.insert(l.poses.end(), v.begin(), v.end());
    }
  }
  return links;
}

namespace {

// Collision intervals per part from the failing waypoints' problems ("link 3 collides with
// 'box' (distance ...)", the robot library's wording).
std::map<std::string, std::vector<std::pair<double, double>>> CollidingParts(
    const std::vector<FailedWaypoint>& failed, double dt_s) {
  std::map<std::string, std::vector<std::pair<double, double>>> parts;
  for (const auto& f : failed) {
    const size_t at = f.problem.find(" collides with ");
    if (at == std::string::npos) continue;
    parts[f.problem.substr(0, at)].emplace_back(f.t_s, f.t_s + dt_s);
  }
  return parts;
}

}  // namespace

void AddRobotNodes(DocumentBuilder& b, const robot::RobotModel& model, const std::string& prefix,
                   const std::vector<double>& t_s,
                   const std::vector<Eigen::Isometry3d>& world_from_base,
                   const std::vector<Eigen::VectorXd>& q,
                   const std::vector<FailedWaypoint>& failed) {
  b.AddLayer("robot", "Robot");
  const auto kept = DecimateIndices(t_s, b.options().rate_hz);
  std::vector<double> kt;
  std::vector<Eigen::Isometry3d> kb;
  std::vector<Eigen::VectorXd> kq;
  for (size_t i : kept) {
    kt.push_back(t_s[i]);
    kb.push_back(world_from_base[i]);
    kq.push_back(q[i]);
  }
  const std::string clock = b.AddClock(prefix, kt);
  const double dt = t_s.size() > 1 ? (t_s.back() - t_s.front()) / double(t_s.size() - 1) : 0.0;
  const auto colliding = CollidingParts(failed, dt);
  for (auto& l : RobotLinkTracks(model, kb, kq)) {
    Json highlights = Json::array();
    if (const auto it = colliding.find(l.part); it != colliding.end()) {
      for (const auto& [t0, t1] : it->second)
        highlights.push_back({{"t0_s", t0}, {"t1_s", t1}, {"color", "#ff0000"}});
    }
    b.AddNode({{"id", prefix + "/" + l.part},
               {"layer", "robot"},
               {"label", fmt::format("{} {}", model.name, l.part)},
               {"shape", {{"type", "capsule"}, {"radius_m", l.radius_m}, {"length_m", l.length_m}}},
               {"color", "#ff8c1a"},
               {"pose", std::vector<double>(l.poses.begin(), l.poses.begin() + 7)},
               {"track", {{"clock", clock}, {"poses", b.Numbers(l.poses)}}},
               {"highlights", std::move(highlights)},
               {"info", {{"robot", model.name}, {"part", l.part}, {"radius_m", l.radius_m}}}});
  }
  // Tool path and failing waypoints (at the tool, by forward kinematics).
  std::vector<double> path;
  for (size_t k = 0; k < q.size(); ++k) {
    const Eigen::Vector3d p =
        world_from_base[k] * robot::ForwardKinematics(model, q[k]).translation();
    path.insert(path.end(), {p.x(), p.y(), p.z()});
  }
  b.AddPolyline({{"id", prefix + "/tool_path"},
                 {"layer", "robot"},
                 {"label", model.name + " tool path"},
                 {"points_m", b.Numbers(path)},
                 {"color", "#ff8c1a"},
                 {"width_px", 1}});
  for (const auto& f : failed) {
    if (f.index >= q.size()) continue;
    b.AddMarker({{"id", fmt::format("{}/failed{}", prefix, f.index)},
                 {"layer", "robot"},
                 {"label", fmt::format("waypoint {} at {:.2f} s", f.index, f.t_s)},
                 {"position_m", {path[3 * f.index], path[3 * f.index + 1], path[3 * f.index + 2]}},
                 {"color", "#ff0000"},
                 {"info", {{"problem", f.problem}}}});
    b.AddEvent(
        f.t_s,
        f.problem.find(" collides with ") != std::string::npos ? "collision" : "waypoint_failed",
        fmt::format("waypoint {}: {}", f.index, f.problem));
  }
  if (!failed.empty()) b.AddLegend("failing waypoint / colliding link", "#ff0000");
}

namespace {

std::vector<FailedWaypoint> FailedWaypoints(const Json& verdict, const std::vector<double>& t_s,
                                            const std::string& source) {
  std::vector<FailedWaypoint> out;
  if (verdict.contains("failed_steps")) {
    for (const auto& s : verdict["failed_steps"]) {
      FailedWaypoint f;
      f.index = s.value("index", size_t{0});
      f.t_s = s.value("t", 0.0);
      f.problem = s.value("problem", std::string());
      out.push_back(f);
    }
  }
  // Task programs report per basic task: the failing one at its start, on the nearest waypoint.
  if (verdict.contains("steps") && verdict["steps"].is_array()) {
    for (const auto& s : verdict["steps"]) {
      if (s.value("passed", true)) continue;
      FailedWaypoint f;
      f.t_s = s.value("t_start", 0.0);
      f.index = static_cast<size_t>(std::lower_bound(t_s.begin(), t_s.end(), f.t_s) - t_s.begin());
      f.index = std::min(f.index, t_s.empty() ? 0 : t_s.size() - 1);
      f.problem = s.value("problem", std::string());
      out.push_back(f);
    }
  }
  return out;
}

// world_from_base as the simulation used it: the program's placement from the verdict, else
// the [simulate] base options the folder's config.toml records.
Eigen::Isometry3d SimulationBase(const fs::path& dir, const Json& verdict) {
  if (verdict.contains("world_from_base")) {
    return PoseFromJson(verdict["world_from_base"], (dir / "verdict.json").string());
  }
  robot::SimulateOptions sim;
  OptionRegistry registry;
  sim.Describe(registry, "simulate");
  if (fs::exists(dir / "config.toml")) registry.ApplyTomlFile((dir / "config.toml").string());
  return sim.WorldFromBase();
}

// A task program ran a bare arm with the on-off gripper of robot::SimulateProgram: its tool
// frame moved out along the flange z by [program] bare_arm_gripper_length_m (the folder's
// config.toml), which the link capsules then draw as the tool stub.
robot::RobotModel ProgramModel(const fs::path& dir, robot::RobotModel model) {
  if (!model.flange_from_tool.isApprox(Eigen::Isometry3d::Identity())) return model;
  robot::ProgramSimOptions program;
  OptionRegistry registry;
  program.Describe(registry, "program");
  if (fs::exists(dir / "config.toml")) registry.ApplyTomlFile((dir / "config.toml").string());
  model.flange_from_tool.translation().z() += program.bare_arm_gripper_length_m;
  return model;
}

}  // namespace

void AddSimulationFolder(DocumentBuilder& b, const std::string& dir_text) {
  const fs::path dir(dir_text);
  const std::string jpath = (dir / "joints.json").string();
  const Json joints = ReadJsonFile(jpath);
  const Json verdict = ReadJsonFile((dir / "verdict.json").string());
  const std::string name = b.options().robot.empty()
                               ? JsonRequire(joints, "robot", jpath).get<std::string>()
                               : b.options().robot;
  robot::RobotModel model = robot::LoadRobotModel(name);
  if (verdict.value("kind", "") == "task-program") model = ProgramModel(dir, model);
  const Json& t = JsonRequire(joints, "t", jpath);
  const Json& q = JsonRequire(joints, "q", jpath);
  if (!t.is_array() || !q.is_array() || t.size() != q.size() || t.empty()) {
    Fail("{}: 't' and 'q' must be arrays of the same non-zero length", jpath);
  }
  std::vector<double> t_s;
  std::vector<Eigen::VectorXd> qs;
  for (size_t k = 0; k < t.size(); ++k) {
    t_s.push_back(t[k].get<double>());
    const auto row = q[k].get<std::vector<double>>();
    if (static_cast<int>(row.size()) != model.dof()) {
      Fail("{}: q[{}] has {} values, {} has {} joints", jpath, k, row.size(), model.name,
           model.dof());
    }
    qs.push_back(Eigen::Map<const Eigen::VectorXd>(row.data(), model.dof()));
  }
  const Eigen::Isometry3d base = SimulationBase(dir, verdict);
  const auto failed = FailedWaypoints(verdict, t_s, dir_text);
  if (!b.options().scene_path.empty() && !b.SceneDrawn(b.options().scene_path)) {
    b.AddSceneObjects(scene::ReadScene(b.options().scene_path), b.options().scene_path);
  }
  AddRobotNodes(b, model, "robot/" + dir.filename().string(), t_s,
                std::vector<Eigen::Isometry3d>(t_s.size(), base), qs, failed);
  b.AddSummary(verdict.value("summary", dir_text));
}

// ---- mobile plans

namespace {

void AddFloorMap(DocumentBuilder& b, const robot::FloorMap& map) {
  b.AddLayer("floor", "Floor map");
  auto ring = [](const robot::Polygon2& poly, double z) {
    std::vector<double> pts;
    for (size_t i = 0; i <= poly.size(); ++i) {
      const auto& p = poly[i % poly.size()];
      pts.insert(pts.end(), {p.x(), p.y(), z});
    }
    return pts;
  };
  for (const auto& w : map.walls) {
    b.AddPolyline({{"id", "floor/" + w.name},
                   {"layer", "floor"},
                   {"label", "wall " + w.name},
                   {"points_m", b.Numbers(ring(w.polygon, 0.0))},
                   {"color", "#333333"}});
  }
  for (const auto& t : map.tables) {
    b.AddPolyline({{"id", "floor/" + t.name},
                   {"layer", "floor"},
                   {"label", "table " + t.name},
                   {"points_m", b.Numbers(ring(t.polygon, t.height_m))},
                   {"color", "#8c564b"},
                   {"info", {{"height_m", t.height_m}}}});
    for (const auto& o : t.objects) {
      b.AddLayer("objects", "Objects");
      b.AddNode(
          {{"id", o.name},
           {"layer", "objects"},
           {"label", o.name},
           {"shape", {{"type", "box"}, {"size_m", {o.size_m.x(), o.size_m.y(), o.size_m.z()}}}},
           {"color", "#1f77b4"},
           {"pose", PoseVector(Eigen::Isometry3d(Eigen::Translation3d(o.position_m)))},
           {"info", {{"table", t.name}}}});
    }
  }
  for (const auto& r : map.regions) {
    b.AddPolyline({{"id", "floor/" + r.name},
                   {"layer", "floor"},
                   {"label", "region " + r.name},
                   {"points_m", b.Numbers(ring(r.polygon, 0.001))},
                   {"color", "#2ca02c"},
                   {"dashed", true}});
  }
}

struct BaseSample {
  double t_s, x, y, yaw;
};

std::vector<BaseSample> BasePoses(const Json& plan, const std::string& source) {
  std::vector<BaseSample> out;
  for (const auto& ph : JsonRequire(plan, "phases", source)) {
    for (const auto& p : JsonRequire(ph, "base_poses", source)) {
      out.push_back({JsonNumber(p, "t", source), JsonNumber(p, "x", source),
                     JsonNumber(p, "y", source), JsonNumber(p, "yaw", source)});
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& c) { return a.t_s < c.t_s; });
  return out;
}

Eigen::Isometry3d BaseAt(const std::vector<BaseSample>& poses, double t) {
  // Linear between the plan's samples (yaw is unwrapped in the file, so it interpolates).
  auto it = std::upper_bound(poses.begin(), poses.end(), t,
                             [](double v, const BaseSample& s) { return v < s.t_s; });
  BaseSample s = it == poses.begin() ? poses.front() : *(it - 1);
  if (it != poses.begin() && it != poses.end() && it->t_s > s.t_s) {
    const double a = (t - s.t_s) / (it->t_s - s.t_s);
    s = {t, s.x + a * (it->x - s.x), s.y + a * (it->y - s.y), s.yaw + a * (it->yaw - s.yaw)};
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(s.x, s.y, 0.0);
  pose.linear() = Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return pose;
}

// The arm's posture at each time: the arm steps' rows spread evenly over each step, held
// between steps (and the first row before the first step).
struct ArmSample {
  double t_s;
  Eigen::VectorXd q;
};

std::vector<ArmSample> ArmSamples(const Json& plan, int dof, const std::string& source) {
  std::vector<ArmSample> out;
  for (const auto& s : JsonRequire(plan, "arm_steps", source)) {
    const double t0 = JsonNumber(s, "t_start_s", source), d = JsonNumber(s, "duration_s", source);
    const auto& rows = JsonRequire(s, "q", source);
    for (size_t k = 0; k < rows.size(); ++k) {
      const auto row = rows[k].get<std::vector<double>>();
      if (static_cast<int>(row.size()) != dof)
        Fail("{}: arm_steps q row has {} values, the arm {}", source, row.size(), dof);
      const double t = rows.size() > 1 ? t0 + d * double(k) / double(rows.size() - 1) : t0;
      out.push_back({t, Eigen::Map<const Eigen::VectorXd>(row.data(), dof)});
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& c) { return a.t_s < c.t_s; });
  return out;
}

}  // namespace

void AddMobilePlan(DocumentBuilder& b, const std::string& path) {
  const Json plan = ReadJsonFile(path);
  AddFloorMap(b, robot::ReadFloorMap(JsonRequire(plan, "map", path).get<std::string>()));
  const auto base_poses = BasePoses(plan, path);
  if (base_poses.empty()) Fail("{}: the plan has no base poses", path);
  const Json& base = JsonRequire(plan, "base", path);
  const Eigen::Isometry3d base_from_arm =
      PoseFromJson(JsonRequire(base, "base_from_arm", path), path);
  const robot::RobotModel arm =
      robot::LoadRobotModel(JsonRequire(plan, "arm", path).get<std::string>());
  const auto arm_samples = ArmSamples(plan, arm.dof(), path);
  if (arm_samples.empty()) Fail("{}: the plan has no arm postures", path);
  // One timeline: every base sample and every arm posture.
  std::vector<double> t_s;
  for (const auto& s : base_poses) t_s.push_back(s.t_s);
  for (const auto& s : arm_samples) t_s.push_back(s.t_s);
  std::sort(t_s.begin(), t_s.end());
  t_s.erase(std::unique(t_s.begin(), t_s.end()), t_s.end());
  std::vector<Eigen::Isometry3d> world_from_arm, world_from_base;
  std::vector<Eigen::VectorXd> q;
  for (double t : t_s) {
    world_from_base.push_back(BaseAt(base_poses, t));
    world_from_arm.push_back(world_from_base.back() * base_from_arm);
    auto it = std::upper_bound(arm_samples.begin(), arm_samples.end(), t,
                               [](double v, const ArmSample& s) { return v < s.t_s; });
    q.push_back(it == arm_samples.begin() ? arm_samples.front().q : (it - 1)->q);
  }
  const std::string stem = fs::path(path).stem().string();
  AddRobotNodes(b, arm, "robot/" + stem + "/arm", t_s, world_from_arm, q, {});
  // The base: a cylinder of the footprint up to the arm's mount.
  const double radius = JsonNumber(base, "footprint_radius_m", path),
               height = base_from_arm.translation().z();
  std::vector<double> kt, track;
  for (size_t i : DecimateIndices(t_s, b.options().rate_hz)) {
    kt.push_back(t_s[i]);
    const auto v = PoseVector(world_from_base[i] * Eigen::Translation3d(0, 0, height / 2));
    track.insert(track.end(), v.begin(), v.end());
  }
  const std::string clock = b.AddClock("robot/" + stem + "/base", kt);
  b.AddNode({{"id", "robot/" + stem + "/base"},
             {"layer", "robot"},
             {"label", base.value("name", "base")},
             {"shape", {{"type", "cylinder"}, {"radius_m", radius}, {"length_m", height}}},
             {"color", "#7f7f7f"},
             {"pose", std::vector<double>(track.begin(), track.begin() + 7)},
             {"track", {{"clock", clock}, {"poses", b.Numbers(track)}}},
             {"info", {{"footprint_radius_m", radius}}}});
  std::vector<double> path_pts;
  for (const auto& s : base_poses) path_pts.insert(path_pts.end(), {s.x, s.y, 0.002});
  b.AddPolyline({{"id", "robot/" + stem + "/base_path"},
                 {"layer", "floor"},
                 {"label", "base path"},
                 {"points_m", b.Numbers(path_pts)},
                 {"color", "#9467bd"}});
  for (const auto& s : JsonRequire(plan, "steps", path)) {
    if (s.value("verdict", "") == "fail") b.AddEvent(0.0, "waypoint_failed", s.value("detail", ""));
  }
  b.AddSummary(plan.value("summary", path));
}

}  // namespace pbdvr::viewer
