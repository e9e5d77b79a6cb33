#include "pbdvr/robot/sim/simulate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/core/random.h"
#include "pbdvr/robot/arm/capsules.h"
#include "pbdvr/scene/geometry.h"
#include "pbdvr/scene/scene.h"

namespace pbdvr::robot {
namespace {

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

bool IsArmLink(const RobotModel& model, const std::string& part) {
  for (int i = 1; i <= model.dof(); ++i) {
    if (part == fmt::format("link {}", i)) return true;
  }
  return false;
}

// Visits (capsule, object, signed distance) for every pair not exempted whose bounding
// distance is below `cutoff`; stops when `visit` returns false.
template <class Visit>
void ForEachClosePair(const RobotModel& model, const Eigen::Isometry3d& world_from_base,
                      const Eigen::VectorXd& q, const scene::Scene& scene,
                      const CollisionExemptions& ex, double cutoff, Visit visit) {
  for (const Capsule& c : RobotCapsules(model, q)) {
    const Eigen::Vector3d a = world_from_base * c.a_m;
    const Eigen::Vector3d b = world_from_base * c.b_m;
    const double length = (b - a).norm();
    Eigen::Isometry3d world_from_capsule = Eigen::Isometry3d::Identity();
    world_from_capsule.translation() = a;
    world_from_capsule.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), (b - a) / length)
            .toRotationMatrix();
    const scene::ConvexPart capsule =
        scene::MakeCapsule(c.radius_m, length, Eigen::Isometry3d::Identity());
    const bool gripper = !IsArmLink(model, c.part);
    for (const auto& object : scene.objects) {
      if (object.role == scene::Role::kTable && c.may_touch_support) continue;
      if (Contains(ex.ignore, object.name)) continue;
      if (gripper && Contains(ex.gripper_ignore, object.name)) continue;
      for (const auto& part : scene::ConvexParts(object)) {
        // Distance() takes the part's own pose: the object's pose times the part's offset.
        const Eigen::Isometry3d world_from_part = object.world_from_object * part.object_from_part;
        if (scene::BoundingDistance(capsule, world_from_capsule, part, world_from_part) > cutoff) {
          continue;
        }
        const double d =
            scene::Distance(capsule, world_from_capsule, part, world_from_part).distance_m;
        if (!visit(c, object, d)) return;
      }
    }
  }
}

// Smallest distance of q to a joint limit, relative to the joint's range.
double LimitMargin(const RobotModel& model, const Eigen::VectorXd& q) {
  double m = 1.0;
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& j = model.joints[static_cast<size_t>(i)];
    m = std::min(m, std::min(q[i] - j.lower, j.upper - q[i]) / (j.upper - j.lower));
  }
  return m;
}

// The first waypoint decides the IK branch of the whole trajectory: among solutions from the
// home pose and 15 deterministic random starts, the one farthest from the joint limits.
IkResult FirstSolution(const RobotModel& model, const Eigen::Isometry3d& base_from_tool,
                       const IkOptions& options) {
  IkOptions single = options;
  single.restarts = 0;
  Rng rng(options.random_seed);
  const Eigen::VectorXd lo = model.Lower(), hi = model.Upper();
  std::optional<IkResult> best;
  for (int start = 0; start < 16; ++start) {
    Eigen::VectorXd seed = model.Home();
    if (start > 0) {
      for (int i = 0; i < model.dof(); ++i) seed[i] = rng.Uniform(lo[i], hi[i]);
    }
    IkResult sol = SolveIk(model, base_from_tool, seed, single);
    if (!sol.converged) continue;
    if (!best || LimitMargin(model, sol.q) > LimitMargin(model, best->q)) best = std::move(sol);
  }
  return best ? *best : SolveIk(model, base_from_tool, model.Home(), options);
}

// Among solutions from 16 deterministic random starts, the one nearest to `previous`.
IkResult SolveNear(const RobotModel& model, const Eigen::Isometry3d& base_from_tool,
                   const Eigen::VectorXd& previous, const IkOptions& options) {
  IkOptions single = options;
  single.restarts = 0;
  Rng rng(options.random_seed + 1);
  const Eigen::VectorXd lo = model.Lower(), hi = model.Upper();
  std::optional<IkResult> best;
  for (int start = 0; start < 16; ++start) {
    Eigen::VectorXd seed(model.dof());
    for (int i = 0; i < model.dof(); ++i) seed[i] = rng.Uniform(lo[i], hi[i]);
    IkResult sol = SolveIk(model, base_from_tool, seed, single);
    if (!sol.converged) continue;
    if (!best ||
        (sol.q - previous).cwiseAbs().maxCoeff() < (best->q - previous).cwiseAbs().maxCoeff()) {
      best = std::move(sol);
    }
  }
  return best ? *best : IkResult{};
}

}  // namespace

std::optional<std::string> FindArmCollision(const RobotModel& model,
                                            const Eigen::Isometry3d& world_from_base,
                                            const Eigen::VectorXd& q, const scene::Scene& scene,
                                            double margin_m, const CollisionExemptions& ex) {
  std::optional<std::string> hit;
  ForEachClosePair(model, world_from_base, q, scene, ex, margin_m,
                   [&](const Capsule& c, const scene::SceneObject& object, double d) {
                     if (d >= margin_m) return true;
                     hit = fmt::format("{} collides with '{}' (distance {:.4f} m)", c.part,
                                       object.name, d);
                     return false;
                   });
  return hit;
}

double ArmClearance(const RobotModel& model, const Eigen::Isometry3d& world_from_base,
                    const Eigen::VectorXd& q, const scene::Scene& scene,
                    const CollisionExemptions& ex) {
  double best = std::numeric_limits<double>::infinity();
  ForEachClosePair(model, world_from_base, q, scene, ex, best,
                   [&](const Capsule&, const scene::SceneObject&, double d) {
                     best = std::min(best, d);
                     return true;
                   });
  return best;
}

std::string SimulateOptions::Check() const {
  for (double v : {base_x_m, base_y_m, base_z_m, base_yaw_deg}) {
    if (!std::isfinite(v)) return "base pose must be finite";
  }
  if (!(collision_margin_m >= 0)) return "collision margin must not be negative";
  return ik.Check();
}

void SimulateOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "base_x_m", &base_x_m, "robot base position in the world, x (m)");
  r.Add(s, "base_y_m", &base_y_m, "robot base position in the world, y (m)");
  r.Add(s, "base_z_m", &base_z_m, "robot base position in the world, z (m)");
  r.Add(s, "base_yaw_deg", &base_yaw_deg, "robot base rotation about world z (deg)");
  r.Add(s, "check_collisions", &check_collisions, "check arm links against the scene");
  r.Add(s, "collision_margin_m", &collision_margin_m, "closer than this counts as a collision (m)");
  r.Add(s, "gripper_may_touch_table", &gripper_may_touch_table,
        "trajectories: gripper parts may touch the table (the object leaves from and lands on it)");
  ik.Describe(r, "ik");
}

Eigen::Isometry3d SimulateOptions::WorldFromBase() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() =
      Eigen::AngleAxisd(base_yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(base_x_m, base_y_m, base_z_m);
  return t;
}

namespace {

// IK for waypoint k at base_from_tool: restarts only for the first waypoint; later ones start
// from the previous solution `q`, so that a trajectory never jumps to another IK branch
// between neighbouring waypoints. `retry`: the fallbacks too (they are costly).
IkResult SolveWaypoint(const SimulateOptions& options, const RobotModel& model,
                       const Eigen::Isometry3d& base_from_tool, const Eigen::VectorXd& q, size_t k,
                       bool retry) {
  IkOptions ik = options.ik;
  if (k > 0) ik.restarts = 0;
  IkResult sol =
      k == 0 ? FirstSolution(model, base_from_tool, ik) : SolveIk(model, base_from_tool, q, ik);
  if (!sol.converged && retry) {
    // Damped least squares crawls near a wrist singularity: a longer solve from the same
    // seed (still no restart, so no jump to another branch).
    ik.max_iterations *= 10;
    sol = SolveIk(model, base_from_tool, q, ik);
  }
  if (!sol.converged && retry) {
    // Stuck against a joint limit: the converged solution nearest to the previous one (a
    // jump, if it is one, fails the joint speed check below).
    IkResult near = SolveNear(model, base_from_tool, q, options.ik);
    if (near.converged) sol = std::move(near);
  }
  return sol;
}

void CheckJointLimits(const RobotModel& model, const Eigen::VectorXd& qk, StepVerdict* v) {
  for (int i = 0; i < model.dof(); ++i) {
    if (qk[i] < model.joints[static_cast<size_t>(i)].lower - 1e-9 ||
        qk[i] > model.joints[static_cast<size_t>(i)].upper + 1e-9) {
      v->within_limits = false;
      if (v->problem.empty()) v->problem = fmt::format("joint {} beyond its limits", i + 1);
    }
  }
}

// The joint speeds from q to qk in dt against vmax.
void CheckJointSpeeds(const Eigen::VectorXd& vmax, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& qk, double dt, StepVerdict* v) {
  const Eigen::VectorXd speed = (qk - q).cwiseAbs() / dt;
  for (int i = 0; i < static_cast<int>(speed.size()); ++i) {
    if (speed[i] > vmax[i]) {
      v->velocity_ok = false;
      if (v->problem.empty()) {
        v->problem =
            fmt::format("joint {} speed {:.2f} above its limit {:.2f}", i + 1, speed[i], vmax[i]);
      }
    }
  }
}

void CheckSceneCollisions(const SimulateOptions& options, const RobotModel& model,
                          const Eigen::Isometry3d& world_from_base, const Eigen::VectorXd& qk,
                          const scene::Scene& scene, StepVerdict* v) {
  CollisionExemptions ex;
  if (options.gripper_may_touch_table) {
    for (const auto& o : scene.objects) {
      if (o.role == scene::Role::kTable) ex.gripper_ignore.push_back(o.name);
    }
  }
  if (const auto hit =
          FindArmCollision(model, world_from_base, qk, scene, options.collision_margin_m, ex)) {
    v->collision_free = false;
    if (v->problem.empty()) v->problem = *hit;
  }
}

std::string SimulationSummary(const RobotModel& model, size_t waypoints,
                              const SimulationResult& result) {
  size_t failed = 0;
  for (const auto& s : result.steps) failed += s.passed() ? 0 : 1;
  return result.passed
             ? fmt::format("{}: pass, {} waypoints reachable, within limits and collision-free",
                           model.name, waypoints)
             : fmt::format("{}: FAIL, {} of {} waypoints fail; first: {}", model.name, failed,
                           waypoints, result.failing_step);
}

}  // namespace

SimulationResult SimulateTrajectory(const SimulateOptions& options, const RobotModel& model,
                                    const std::vector<TimedPose>& waypoints,
                                    const scene::Scene* scene) {
  if (const auto why = options.Check(); !why.empty()) throw Error(why);
  if (waypoints.empty()) Fail("simulate: the trajectory has no waypoints");
  const Eigen::Isometry3d world_from_base = options.WorldFromBase();
  const Eigen::Isometry3d base_from_world = world_from_base.inverse();
  const Eigen::VectorXd vmax = model.MaxVelocity();
  SimulationResult result;
  Eigen::VectorXd q = model.Home();
  for (size_t k = 0; k < waypoints.size(); ++k) {
    const TimedPose& w = waypoints[k];
    Eigen::Isometry3d world_from_tool = Eigen::Isometry3d::Identity();
    world_from_tool.linear() = w.orientation.value_or(ToolDown()).normalized().toRotationMatrix();
    world_from_tool.translation() = w.position_m;
    // The fallbacks only where the previous waypoint was reached.
    const bool retry = k > 0 && result.steps.back().reachable;
    const IkResult sol =
        SolveWaypoint(options, model, base_from_world * world_from_tool, q, k, retry);
    StepVerdict v;
    v.index = k;
    v.t_s = w.t_s;
    v.reachable = sol.converged;
    result.max_position_error_m = std::max(result.max_position_error_m, sol.position_error_m);
    if (!sol.converged) {
      v.problem = fmt::format("unreachable (IK error {:.4f} m, {:.3f} rad)", sol.position_error_m,
                              sol.orientation_error_rad);
    }
    const Eigen::VectorXd& qk = sol.q;
    CheckJointLimits(model, qk, &v);
    if (k > 0) {
      const double dt = w.t_s - waypoints[k - 1].t_s;
      if (!(dt > 0)) Fail("simulate: waypoint {} time {} s does not increase", k, w.t_s);
      CheckJointSpeeds(vmax, q, qk, dt, &v);
    }
    if (scene && options.check_collisions) {
      CheckSceneCollisions(options, model, world_from_base, qk, *scene, &v);
    }
    q = qk;
    result.t_s.push_back(w.t_s);
    result.q.push_back(qk);
    if (!v.passed() && result.passed) {
      result.passed = false;
      result.failing_step = fmt::format("waypoint {} (t={:.3f} s): {}", k, w.t_s, v.problem);
    }
    result.steps.push_back(std::move(v));
  }
  result.summary = SimulationSummary(model, waypoints.size(), result);
  return result;
}

std::vector<TimedPose> ReadTrajectoryWaypoints(const Json& j, const std::string& source) {
  if (!j.is_object() || !j.contains("waypoints") || !j["waypoints"].is_array()) {
    Fail("{}: not a robot-ready trajectory (no 'waypoints' list)", source);
  }
  std::vector<TimedPose> out;
  size_t i = 0;
  for (const auto& w : j["waypoints"]) {
    const std::string where = fmt::format("{}: waypoints[{}]", source, i++);
    TimedPose p;
    p.t_s = JsonNumber(w, "t", where);
    p.position_m = Eigen::Vector3d(JsonNumber(w, "x", where), JsonNumber(w, "y", where),
                                   JsonNumber(w, "z", where));
    if (w.contains("qw")) {
      Eigen::Quaterniond q(JsonNumber(w, "qw", where), JsonNumber(w, "qx", where),
                           JsonNumber(w, "qy", where), JsonNumber(w, "qz", where));
      if (std::abs(q.norm() - 1.0) > 1e-3) Fail("{}: quaternion is not unit", where);
      p.orientation = q.normalized();
    }
    if (!out.empty() && !(p.t_s > out.back().t_s)) Fail("{}: time does not increase", where);
    out.push_back(p);
  }
  if (out.empty()) Fail("{}: the trajectory has no waypoints", source);
  return out;
}

bool IsPregraspPlan(const Json& j) {
  return j.is_object() && j.contains("format") && j["format"] == "pbdvr pregrasp plan";
}

std::vector<TimedPose> ReadPregraspWaypoints(const Json& plan, const std::string& source) {
  std::vector<TimedPose> out =
      ReadTrajectoryWaypoints(JsonRequire(plan, "trajectory", source), source + ": trajectory");
  const Json& o = JsonRequire(plan, "orientations", source);
  if (!o.is_array() || o.size() != out.size()) {
    Fail("{}: 'orientations' must hold one pose per waypoint ({} waypoints)", source, out.size());
  }
  const Eigen::Quaterniond hand_to_tool(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  for (size_t k = 0; k < out.size(); ++k) {
    const std::string where = fmt::format("{}: orientations[{}]", source, k);
    const Json& q = JsonRequire(o[k], "q", where);
    if (!q.is_array() || q.size() != 4) Fail("{}: 'q' must be [w, x, y, z]", where);
    Eigen::Quaterniond world_from_hand;
    for (int i = 0; i < 4; ++i) {
      if (!q[static_cast<size_t>(i)].is_number()) Fail("{}: 'q' must be numbers", where);
    }
    world_from_hand = Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(),
                                         q[3].get<double>());
    if (!(std::abs(world_from_hand.norm() - 1.0) < 1e-3)) Fail("{}: quaternion is not unit", where);
    out[k].orientation = (world_from_hand.normalized() * hand_to_tool).normalized();
  }
  return out;
}

Json SimulationToJson(const SimulationResult& r, const RobotModel& model) {
  Json names = Json::array();
  for (const auto& joint : model.joints) names.push_back(joint.name);
  Json q = Json::array();
  for (const auto& v : r.q) q.push_back(std::vector<double>(v.data(), v.data() + v.size()));
  Json problems = Json::array();
  for (const auto& s : r.steps) {
    if (!s.passed()) problems.push_back({{"index", s.index}, {"t", s.t_s}, {"problem", s.problem}});
  }
  return Json{{"robot", model.name},
              {"joint_names", names},
              {"passed", r.passed},
              {"failing_step", r.failing_step},
              {"summary", r.summary},
              {"max_position_error_m", r.max_position_error_m},
              {"t", r.t_s},
              {"q", q},
              {"failed_steps", problems}};
}

std::string JointsCsv(const SimulationResult& r, const RobotModel& model) {
  std::ostringstream ss;
  CsvWriter w(ss);
  std::vector<std::string> header{"t"};
  for (const auto& joint : model.joints) header.push_back(joint.name);
  w.Row(header);
  for (size_t k = 0; k < r.q.size(); ++k) {
    w << r.t_s[k];
    for (int i = 0; i < r.q[k].size(); ++i) w << r.q[k][i];
    w.End();
  }
  return ss.str();
}

Json JointsJson(const SimulationResult& r, const RobotModel& model) {
  const Json j = SimulationToJson(r, model);
  return Json{
      {"robot", model.name}, {"joint_names", j["joint_names"]}, {"t", j["t"]}, {"q", j["q"]}};
}

}  // namespace pbdvr::robot
