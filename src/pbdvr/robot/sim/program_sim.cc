#include "pbdvr/robot/sim/program_sim.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/scene/geometry.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/session.h"
#include "pbdvr/task/demonstration.h"

namespace pbdvr::robot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using PoseMap = std::map<std::string, Eigen::Isometry3d>;

double FiniteValue(const Json& j, const std::string& key, const std::string& where) {
  const double v = JsonNumber(j, key, where);
  if (!std::isfinite(v)) Fail("{}: '{}' is not a finite number", where, key);
  return v;
}

std::string RequireString(const Json& j, const std::string& key, const std::string& where) {
  const Json& v = JsonRequire(j, key, where);
  if (!v.is_string()) Fail("{}: '{}' must be a string", where, key);
  return v.get<std::string>();
}

task::BasicOp ParseOp(const std::string& name, const std::string& where) {
  for (auto op : {task::BasicOp::kMoveXy, task::BasicOp::kMoveZ, task::BasicOp::kRotZ,
                  task::BasicOp::kAttachObj, task::BasicOp::kDetachObj}) {
    if (task::BasicOpName(op) == name) return op;
  }
  Fail("{}: unknown basic task '{}' (known: Move_xy, Move_z, Rot_z, AttachObj, DetachObj)", where,
       name);
}

// Smallest signed distance between two objects (every part pair).
double ObjectDistance(const scene::SceneObject& a, const Eigen::Isometry3d& world_from_a,
                      const scene::SceneObject& b, const Eigen::Isometry3d& world_from_b) {
  double best = kInf;
  for (const auto& pa : scene::ConvexParts(a)) {
    for (const auto& pb : scene::ConvexParts(b)) {
      best = std::min(best, scene::Distance(pa, world_from_a * pa.object_from_part, pb,
                                            world_from_b * pb.object_from_part)
                                .distance_m);
    }
  }
  return best;
}

// The part with every face moved inwards by `inset` (a box resting on the table is then
// clearly apart from it: GJK distances of separated shapes are exact, EPA penetration depths of
// touching faces are not, by up to a centimetre on the 2 m table slab).
scene::ConvexPart Inset(const scene::ConvexPart& part, double inset) {
  using Kind = scene::ConvexPart::Kind;
  switch (part.kind) {
    case Kind::kBox:
      return scene::MakeBox((part.size_m.array() - 2 * inset).max(1e-4).matrix(),
                            part.object_from_part);
    case Kind::kCylinder:
      return scene::MakeCylinder(std::max(1e-4, part.size_m.x() - inset),
                                 std::max(1e-4, part.size_m.z() - 2 * inset),
                                 part.object_from_part);
    case Kind::kSphere:
      return scene::MakeSphere(std::max(1e-4, part.size_m.x() - inset), part.object_from_part);
    case Kind::kCapsule:
      return scene::MakeCapsule(std::max(1e-4, part.size_m.x() - inset), part.size_m.z(),
                                part.object_from_part);
  }
  return part;
}

// Clearance of the carried object `a` from `b`: the distance of `a` inset by `tolerance`, less
// the tolerance. Negative below -tolerance only when a penetrates b deeper than the tolerance.
double CarriedClearance(const scene::SceneObject& a, const Eigen::Isometry3d& world_from_a,
                        const scene::SceneObject& b, const Eigen::Isometry3d& world_from_b,
                        double tolerance) {
  double best = kInf;
  for (const auto& pa : scene::ConvexParts(a)) {
    const scene::ConvexPart inset = Inset(pa, tolerance);
    for (const auto& pb : scene::ConvexParts(b)) {
      best = std::min(best, scene::Distance(inset, world_from_a * inset.object_from_part, pb,
                                            world_from_b * pb.object_from_part)
                                .distance_m);
    }
  }
  return best - tolerance;
}

// One sampled tool pose with the state it belongs to.
struct Sample {
  TimedPose pose;
  int step = -1;        // index into the verdict list
  std::string carried;  // object held
  Eigen::Isometry3d world_from_carried = Eigen::Isometry3d::Identity();
  size_t state = 0;  // index of the object poses in force
  size_t task = 0;   // index of the task (for exemptions)
};

}  // namespace

double TrapezoidProfile::Duration() const {
  if (!(length > 0)) return 0.0;
  const double ramp = speed / accel;  // time to reach the cruise speed
  if (accel * ramp * ramp >= length) return 2.0 * std::sqrt(length / accel);  // triangle
  return 2.0 * ramp + (length - accel * ramp * ramp) / speed;
}

double TrapezoidProfile::Position(double t) const {
  const double total = Duration();
  if (total <= 0 || t <= 0) return 0.0;
  if (t >= total) return length;
  const double peak = std::min(speed, std::sqrt(accel * length));
  const double ramp = peak / accel;
  if (t < ramp) return 0.5 * accel * t * t;
  const double ramp_distance = 0.5 * accel * ramp * ramp;
  if (t < total - ramp) return ramp_distance + peak * (t - ramp);
  const double left = total - t;
  return length - 0.5 * accel * left * left;
}

std::string WorkspaceScenePath(const std::string& workspace) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (workspace.size() > 5 && workspace.substr(workspace.size() - 5) == ".json" &&
      fs::is_regular_file(workspace, ec)) {
    return workspace;
  }
  const std::string path =
      std::string(PBDVR_SOURCE_DIR) + "/datasets/scenes/" + workspace + ".json";
  if (workspace.empty() || workspace.find('/') != std::string::npos) return {};
  return fs::is_regular_file(path, ec) ? path : std::string();
}

scene::Scene ProgramScene(const TaskProgram& program, const std::string& scene_path) {
  if (!scene_path.empty()) return scene::ReadScene(scene_path);
  const std::string kSessionSuffix = " (objects)";
  if (program.workspace.ends_with(kSessionSuffix)) {
    const std::string session_path =
        program.workspace.substr(0, program.workspace.size() - kSessionSuffix.size());
    if (session::IsSessionFile(session_path)) {
      return task::SessionScene(session::SessionReader(session_path), "");
    }
  }
  const std::string path = WorkspaceScenePath(program.workspace);
  if (path.empty()) {
    Fail("{}: workspace '{}' has no scene file (datasets/scenes/{}.json): pass --scene",
         program.source, program.workspace, program.workspace);
  }
  return scene::ReadScene(path);
}

bool IsTaskProgram(const Json& j) {
  return j.is_object() && j.contains("format") && j["format"] == "pbdvr-task-program";
}

TaskProgram ReadTaskProgram(const Json& j, const std::string& source) {
  if (!IsTaskProgram(j))
    Fail("{}: not a task program (no \"format\": \"pbdvr-task-program\")", source);
  TaskProgram p;
  p.source = source;
  p.workspace = RequireString(j, "workspace", source);
  const Json& env = JsonRequire(j, "environment", source);
  p.table_z_m = FiniteValue(env, "TABLE", source + ": environment");
  p.top_z_m = FiniteValue(env, "TOP", source + ": environment");
  const Json& tasks = JsonRequire(j, "tasks", source);
  if (!tasks.is_array()) Fail("{}: 'tasks' must be a list", source);
  for (size_t k = 0; k < tasks.size(); ++k) {
    const std::string where = fmt::format("{}: tasks[{}]", source, k);
    const Json& t = tasks[k];
    if (!t.is_object()) Fail("{}: must be an object", where);
    ProgramTask task;
    task.index = static_cast<int>(k + 1);
    task.type = RequireString(t, "type", where);
    task.object = RequireString(t, "object", where);
    if (t.contains("target") && t["target"].is_string()) task.target = t["target"];
    task.pick = PoseFromJson(JsonRequire(t, "pick_pose", where), where + ".pick_pose");
    task.place = PoseFromJson(JsonRequire(t, "place_pose", where), where + ".place_pose");
    const Json& basic = JsonRequire(t, "basic_tasks", where);
    if (!basic.is_array() || basic.empty())
      Fail("{}: 'basic_tasks' must be a non-empty list", where);
    for (size_t i = 0; i < basic.size(); ++i) {
      const std::string w = fmt::format("{}.basic_tasks[{}]", where, i);
      const Json& b = basic[i];
      if (!b.is_object()) Fail("{}: must be an object", w);
      task::BasicTask bt;
      bt.op = ParseOp(RequireString(b, "op", w), w);
      if (b.contains("arg") && b["arg"].is_string()) bt.arg = b["arg"];
      switch (bt.op) {
        case task::BasicOp::kMoveXy:
          bt.x_m = FiniteValue(b, "x_m", w);
          bt.y_m = FiniteValue(b, "y_m", w);
          break;
        case task::BasicOp::kMoveZ:
          bt.z_m = FiniteValue(b, "z_m", w);
          break;
        case task::BasicOp::kRotZ:
          bt.yaw_rad = FiniteValue(b, "yaw_rad", w);
          break;
        default:
          if (b.contains("object") && b["object"] != task.object) {
            Fail("{}: object '{}' differs from the task's object '{}'", w,
                 b["object"].is_string() ? b["object"].get<std::string>() : b["object"].dump(),
                 task.object);
          }
      }
      task.basic.push_back(bt);
    }
    p.tasks.push_back(std::move(task));
  }
  if (p.tasks.empty()) Fail("{}: the program has no tasks", source);
  return p;
}

std::string ProgramSimOptions::Check() const {
  for (double v : {speed_m_s, accel_m_s2, yaw_speed_rad_s, yaw_accel_rad_s2, sample_period_s}) {
    if (!(v > 0) || !std::isfinite(v))
      return "program speeds, accelerations and sample period must be positive";
  }
  for (double v : {attach_tolerance_m, contact_tolerance_m, bare_arm_gripper_length_m}) {
    if (!(v >= 0) || !std::isfinite(v)) return "program tolerances and gripper length must be >= 0";
  }
  if (ToString(placement).empty()) return "program.placement must be options or thesis";
  return {};
}

void ProgramSimOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "speed_m_s", &speed_m_s, "cruise speed of Move_xy and Move_z (m/s)");
  r.Add(s, "accel_m_s2", &accel_m_s2, "acceleration limit of Move_xy and Move_z (m/s^2)");
  r.Add(s, "yaw_speed_rad_s", &yaw_speed_rad_s, "cruise speed of Rot_z (rad/s)");
  r.Add(s, "yaw_accel_rad_s2", &yaw_accel_rad_s2, "acceleration limit of Rot_z (rad/s^2)");
  r.Add(s, "sample_period_s", &sample_period_s, "time between waypoints within a move (s)");
  r.Add(s, "attach_tolerance_m", &attach_tolerance_m,
        "AttachObj: largest tool distance from the object's centre (m)");
  r.Add(s, "contact_tolerance_m", &contact_tolerance_m,
        "carried object: penetration still counted as contact, not collision (m)");
  r.Add(s, "bare_arm_gripper_length_m", &bare_arm_gripper_length_m,
        "gripper length added along the flange z when the robot has no gripper (m)");
  r.Add(s, "yaw_before_release", &yaw_before_release,
        "turn to the place yaw during the Move_xy to the place (else literally after DetachObj)");
  r.AddEnum(s, "placement", &placement, kBasePlacementNames,
            "robot base: options (simulate.base_*) or thesis (the documented placement for the "
            "assembly workspaces; pbdvr simulate picks it for ch3-* workspaces unless "
            "simulate.base_* are set)");
}

Eigen::Isometry3d ThesisBasePlacement() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(0.0, 0.5, 0.4);
  return t;
}

std::string BasicStepVerdict::Name() const {
  return fmt::format("task {} step {} {}", task, step, text);
}

namespace {

// `simulate` with the base where options.placement puts it.
SimulateOptions PlacedBase(const ProgramSimOptions& options, const SimulateOptions& simulate) {
  SimulateOptions sim = simulate;
  if (options.placement == BasePlacement::kThesis) {
    const Eigen::Isometry3d b = ThesisBasePlacement();
    sim.base_x_m = b.translation().x();
    sim.base_y_m = b.translation().y();
    sim.base_z_m = b.translation().z();
    sim.base_yaw_deg = scene::Yaw(b) * 180.0 / M_PI;
  }
  return sim;
}

// Objects the gripper may touch during `task`: its object and the supports of the object at the
// pick (`now`) and at the place.
std::vector<std::string> GripperIgnore(const ProgramSimOptions& options, const ProgramTask& task,
                                       const scene::SceneObject& object, const scene::Scene& scene,
                                       const PoseMap& now) {
  const double contact = options.contact_tolerance_m + 1e-3;
  std::vector<std::string> ignore{object.name};
  if (!task.target.empty()) ignore.push_back(task.target);  // the support or container
  for (const auto& o : scene.objects) {
    if (o.name == object.name) continue;
    if (ObjectDistance(object, now.at(object.name), o, now.at(o.name)) < contact ||
        ObjectDistance(object, task.place, o, now.at(o.name)) < contact) {
      ignore.push_back(o.name);
    }
  }
  return ignore;
}

// The tool's path through the basic tasks, sampled every sample_period_s along trapezoidal
// profiles, with the object poses in force: a new state after each release.
class ToolPath {
 public:
  ToolPath(const ProgramSimOptions& options, const TaskProgram& program, const scene::Scene& scene)
      : options_(options), states_(1) {
    for (const auto& o : scene.objects) states_[0][o.name] = o.world_from_object;
    // At rest above the first pick, in the transport plane.
    p_ = Eigen::Vector3d(program.tasks.front().pick.translation().x(),
                         program.tasks.front().pick.translation().y(), program.top_z_m);
    Push(0.0);
  }

  // Runs basic task i of `task` (task number k, verdict number step) and returns what went
  // wrong ("" when nothing).
  std::string Run(size_t k, int step, const ProgramTask& task, size_t i,
                  const scene::SceneObject& object) {
    task_ = k;
    step_ = step;
    const task::BasicTask& b = task.basic[i];
    switch (b.op) {
      case task::BasicOp::kMoveXy: {
        double yaw1 = yaw_;
        // Turn to the place yaw on the way to the place, when a later Rot_z comes after the
        // release (table 3.1's order).
        if (options_.yaw_before_release && !carried_.empty()) {
          for (size_t j = i + 1; j < task.basic.size(); ++j) {
            if (task.basic[j].op == task::BasicOp::kRotZ) yaw1 = task.basic[j].yaw_rad;
          }
        }
        Move(Eigen::Vector3d(b.x_m, b.y_m, p_.z()), yaw1);
        return {};
      }
      case task::BasicOp::kMoveZ:
        Move(Eigen::Vector3d(p_.x(), p_.y(), b.z_m), yaw_);
        return {};
      case task::BasicOp::kRotZ:
        Move(p_, b.yaw_rad);
        return {};
      case task::BasicOp::kAttachObj:
        return Attach(object);
      case task::BasicOp::kDetachObj:
        return Detach(object);
    }
    return {};
  }

  const std::vector<Sample>& samples() const { return samples_; }
  const std::vector<PoseMap>& states() const { return states_; }
  double t() const { return t_; }

 private:
  void Push(double time) {
    Sample s;
    s.pose.t_s = time;
    s.pose.position_m = p_;
    s.pose.orientation = Eigen::Quaterniond(ToolDownPose(p_, yaw_).linear());
    s.step = step_;
    s.carried = carried_;
    s.world_from_carried = ToolDownPose(p_, yaw_) * tool_from_carried_;
    s.state = states_.size() - 1;
    s.task = task_;
    samples_.push_back(s);
  }

  void Move(const Eigen::Vector3d& p1, double yaw1) {
    const Eigen::Vector3d p0 = p_;
    const double yaw0 = yaw_;
    const double turn = std::remainder(yaw1 - yaw0, 2 * M_PI);
    const TrapezoidProfile lin{(p1 - p0).norm(), options_.speed_m_s, options_.accel_m_s2};
    const TrapezoidProfile rot{std::abs(turn), options_.yaw_speed_rad_s, options_.yaw_accel_rad_s2};
    const double tl = lin.Duration(), tr = rot.Duration();
    const double total = std::max(tl, tr);
    if (total <= 0) return;
    const int n = static_cast<int>(std::ceil(total / options_.sample_period_s - 1e-9));
    for (int k = 1; k <= n; ++k) {
      const double tk = std::min(total, k * options_.sample_period_s);
      const double rl = tl > 0 ? lin.Position(tk * tl / total) / lin.length : 1.0;
      const double rr = tr > 0 ? rot.Position(tk * tr / total) / rot.length : 1.0;
      p_ = p0 + rl * (p1 - p0);
      yaw_ = yaw0 + rr * turn;
      Push(t_ + tk);
    }
    p_ = p1;
    yaw_ = yaw0 + turn;
    t_ += total;
  }

  std::string Attach(const scene::SceneObject& object) {
    const Eigen::Isometry3d& world_from_object = states_.back().at(object.name);
    const double d = (world_from_object.translation() - p_).norm();
    if (!carried_.empty()) return fmt::format("the gripper already holds '{}'", carried_);
    if (d > options_.attach_tolerance_m) {
      return fmt::format(
          "tool is {:.4f} m from the centre of '{}' (tolerance {:.4f} m): nothing to grasp", d,
          object.name, options_.attach_tolerance_m);
    }
    carried_ = object.name;
    tool_from_carried_ = ToolDownPose(p_, yaw_).inverse() * world_from_object;
    return {};
  }

  std::string Detach(const scene::SceneObject& object) {
    if (carried_ != object.name) {
      return carried_.empty()
                 ? fmt::format("the gripper does not hold '{}'", object.name)
                 : fmt::format("the gripper holds '{}', not '{}'", carried_, object.name);
    }
    PoseMap next = states_.back();
    next[carried_] = ToolDownPose(p_, yaw_) * tool_from_carried_;
    states_.push_back(std::move(next));
    carried_.clear();
    tool_from_carried_ = Eigen::Isometry3d::Identity();
    return {};
  }

  const ProgramSimOptions& options_;
  std::vector<PoseMap> states_;
  std::vector<Sample> samples_;
  Eigen::Vector3d p_;
  double yaw_ = 0.0, t_ = 0.0;
  std::string carried_;
  Eigen::Isometry3d tool_from_carried_ = Eigen::Isometry3d::Identity();
  size_t task_ = 0;
  int step_ = -1;
};

// What is wrong at each waypoint, and the carried object's and the arm's clearances there.
struct WaypointChecks {
  std::vector<std::string> problems;
  std::vector<double> carried_clearance, arm_clearance;
};

WaypointChecks CheckWaypoints(const ProgramSimOptions& options, const SimulateOptions& sim,
                              const ProgramSimulationResult& result,
                              const std::vector<Sample>& samples,
                              const std::vector<PoseMap>& states,
                              const std::vector<std::vector<std::string>>& gripper_ignore,
                              const scene::Scene& scene) {
  WaypointChecks c;
  c.problems.resize(samples.size());
  c.carried_clearance.assign(samples.size(), kInf);
  c.arm_clearance.assign(samples.size(), kInf);
  scene::Scene current = scene;
  for (size_t w = 0; w < samples.size(); ++w) {
    const Sample& s = samples[w];
    for (auto& o : current.objects) o.world_from_object = states[s.state].at(o.name);
    if (!s.carried.empty()) {
      for (auto& o : current.objects) {
        if (o.name == s.carried) o.world_from_object = s.world_from_carried;
      }
    }
    const StepVerdict& kv = result.motion.steps[w];
    if (!kv.passed()) c.problems[w] = kv.problem;
    if (!sim.check_collisions) continue;
    if (!s.carried.empty()) {
      const scene::SceneObject& held = *current.Find(s.carried);
      for (const auto& o : current.objects) {
        if (o.name == s.carried) continue;
        const double d = CarriedClearance(held, s.world_from_carried, o, o.world_from_object,
                                          options.contact_tolerance_m);
        c.carried_clearance[w] = std::min(c.carried_clearance[w], d);
        if (d <= -options.contact_tolerance_m && c.problems[w].empty()) {
          c.problems[w] = fmt::format("carried '{}' collides with '{}' (penetration {:.4f} m)",
                                      s.carried, o.name, -d);
        }
      }
    }
    CollisionExemptions ex;
    if (!s.carried.empty()) ex.ignore.push_back(s.carried);
    ex.gripper_ignore = gripper_ignore[s.task];
    c.arm_clearance[w] =
        ArmClearance(result.model, result.world_from_base, result.motion.q[w], current, ex);
    if (c.arm_clearance[w] < sim.collision_margin_m && c.problems[w].empty()) {
      c.problems[w] = FindArmCollision(result.model, result.world_from_base, result.motion.q[w],
                                       current, sim.collision_margin_m, ex)
                          .value_or("arm too close to the scene");
    }
  }
  return c;
}

// Each step takes the smallest clearances and the first problem of its waypoints.
void FoldIntoSteps(const WaypointChecks& c, const std::vector<Sample>& samples,
                   ProgramSimulationResult* result) {
  for (size_t i = 0; i < result->steps.size(); ++i) {
    BasicStepVerdict& v = result->steps[i];
    // The start pose counts with the first step.
    const size_t first = i == 0 ? 0 : v.first_waypoint;
    v.carried_clearance_m = kInf;
    v.arm_clearance_m = kInf;
    for (size_t w = first; w < v.end_waypoint; ++w) {
      v.carried_clearance_m = std::min(v.carried_clearance_m, c.carried_clearance[w]);
      v.arm_clearance_m = std::min(v.arm_clearance_m, c.arm_clearance[w]);
      if (v.problem.empty() && !c.problems[w].empty()) {
        v.problem = fmt::format("at t={:.2f} s: {}", samples[w].pose.t_s, c.problems[w]);
      }
    }
    if (!v.passed() && result->passed) {
      result->passed = false;
      result->failing_step = v.Name() + ": " + v.problem;
    }
  }
}

// Every object and target the program names is in the scene.
void RequireProgramObjects(const TaskProgram& program, const scene::Scene& scene) {
  for (const auto& t : program.tasks) {
    const std::string where =
        fmt::format("{}: task {} ({} of '{}')", program.source, t.index, t.type, t.object);
    scene.Require(t.object, where);
    if (!t.target.empty()) scene.Require(t.target, where);
  }
}

std::string ProgramSummary(const RobotModel& model, const TaskProgram& program,
                           const ProgramSimulationResult& result, size_t waypoints, double t_s) {
  size_t failed = 0;
  for (const auto& v : result.steps) failed += v.passed() ? 0 : 1;
  return result.passed
             ? fmt::format(
                   "{}: pass, {} tasks ({} basic tasks, {} waypoints, {:.1f} s) reachable, "
                   "within limits and collision-free",
                   model.name, program.tasks.size(), result.steps.size(), waypoints, t_s)
             : fmt::format("{}: FAIL, {} of {} basic tasks fail; first: {}", model.name, failed,
                           result.steps.size(), result.failing_step);
}

}  // namespace

ProgramSimulationResult SimulateProgram(const ProgramSimOptions& options,
                                        const SimulateOptions& simulate, const RobotModel& model,
                                        const TaskProgram& program, const scene::Scene& scene) {
  if (const auto why = options.Check(); !why.empty()) throw Error(why);
  if (const auto why = simulate.Check(); !why.empty()) throw Error(why);
  RequireProgramObjects(program, scene);
  ProgramSimulationResult result;
  result.model = model;
  if (model.flange_from_tool.isApprox(Eigen::Isometry3d::Identity())) {
    result.model.flange_from_tool.translation().z() += options.bare_arm_gripper_length_m;
  }
  const SimulateOptions sim = PlacedBase(options, simulate);
  result.world_from_base = sim.WorldFromBase();

  // The tool path of every basic task, and what the gripper may touch in each task.
  ToolPath path(options, program, scene);
  std::vector<std::vector<std::string>> gripper_ignore;
  for (size_t k = 0; k < program.tasks.size(); ++k) {
    const ProgramTask& task = program.tasks[k];
    const scene::SceneObject& object = scene.Require(task.object, program.source);
    gripper_ignore.push_back(GripperIgnore(options, task, object, scene, path.states().back()));
    for (size_t i = 0; i < task.basic.size(); ++i) {
      BasicStepVerdict v;
      v.task = task.index;
      v.step = static_cast<int>(i + 1);
      v.text = task.basic[i].Text();
      v.t_start_s = path.t();
      v.first_waypoint = path.samples().size();
      v.problem = path.Run(k, static_cast<int>(result.steps.size()), task, i, object);
      v.t_end_s = path.t();
      v.end_waypoint = path.samples().size();
      result.steps.push_back(std::move(v));
    }
  }
  const std::vector<Sample>& samples = path.samples();
  result.waypoints.reserve(samples.size());
  for (const auto& s : samples) {
    result.waypoints.push_back(s.pose);
    result.carried.push_back(s.carried);
  }

  // The arm through the waypoints, then collisions against the scene as it is at each one.
  SimulateOptions kinematic = sim;
  kinematic.check_collisions = false;
  result.motion = SimulateTrajectory(kinematic, result.model, result.waypoints, nullptr);
  const WaypointChecks checks =
      CheckWaypoints(options, sim, result, samples, path.states(), gripper_ignore, scene);
  FoldIntoSteps(checks, samples, &result);
  result.final_poses = path.states().back();
  result.summary = ProgramSummary(model, program, result, samples.size(), path.t());
  return result;
}

}  // namespace pbdvr::robot
