#include "pbdvr/task/program.h"

#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/options.h"
#include "pbdvr/core/time.h"

namespace pbdvr::task {
namespace {

BasicTask Op(BasicOp op, std::string arg) {
  BasicTask t;
  t.op = op;
  t.arg = std::move(arg);
  return t;
}

Eigen::Isometry3d WithYaw(const Eigen::Isometry3d& p, double yaw) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = p.translation();
  out.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return out;
}

}  // namespace

std::string_view BasicOpName(BasicOp op) {
  static constexpr std::string_view kNames[] = {"Move_xy", "Move_z", "Rot_z", "AttachObj",
                                                "DetachObj"};
  return kNames[static_cast<int>(op)];
}

std::string BasicTask::Text() const {
  if (op == BasicOp::kAttachObj || op == BasicOp::kDetachObj) return std::string(BasicOpName(op));
  return fmt::format("{}({})", BasicOpName(op), arg);
}

std::vector<BasicTask> SymbolicDecomposition(TaskType type) {
  const char* down = type == TaskType::kPickAndPlaceOnTable ? "TABLE"
                     : type == TaskType::kPickAndPlaceOnObj ? "z_f"
                                                            : "DOWN";
  return {Op(BasicOp::kMoveXy, "x_i, y_i"), Op(BasicOp::kMoveZ, "z_i"),
          Op(BasicOp::kRotZ, "θ_i"),        Op(BasicOp::kAttachObj, ""),
          Op(BasicOp::kMoveZ, "TOP"),       Op(BasicOp::kMoveXy, "x_f, y_f"),
          Op(BasicOp::kMoveZ, down),        Op(BasicOp::kDetachObj, ""),
          Op(BasicOp::kMoveZ, "TOP"),       Op(BasicOp::kRotZ, "θ_f")};
}

std::string ProgramOptions::Check() const {
  if (!(top_clearance_m > 0.0 && top_clearance_m < 2.0)) {
    return "program.top_clearance_m must be in (0, 2)";
  }
  if (!(insertion_depth_m >= 0.0 && insertion_depth_m < 1.0)) {
    return "program.insertion_depth_m must be in [0, 1)";
  }
  return {};
}

void ProgramOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "top_clearance_m", &top_clearance_m,
        "TOP: transport plane of the object's bottom above the table (m)");
  r.Add(section, "insertion_depth_m", &insertion_depth_m,
        "DOWN: peg bottom below the container top at release (m)");
}

bool Program::complete() const {
  for (const auto& i : issues) {
    if (IsFailure(i.kind)) return false;
  }
  return true;
}

Program GenerateProgram(const ProgramOptions& options, const std::vector<HighLevelTask>& tasks,
                        const std::vector<Issue>& issues, const scene::Scene& workspace) {
  if (auto why = options.Check(); !why.empty()) throw Error(why);
  Program program;
  program.workspace = workspace.name.empty() ? workspace.source : workspace.name;
  program.issues = issues;
  Environment& env = program.environment;
  env.table_z_m = workspace.table_z_m();
  env.top_z_m = env.table_z_m + options.top_clearance_m;
  scene::PoseMap state;
  for (const auto& o : workspace.objects) {
    state[o.name] = o.world_from_object;
    if (o.shape == scene::Shape::kContainer) {
      env.down_z_m[o.name] =
          o.world_from_object.translation().z() + o.HalfHeight() - options.insertion_depth_m;
    }
  }
  for (size_t k = 0; k < tasks.size(); ++k) {
    const HighLevelTask& t = tasks[k];
    const std::string where =
        fmt::format("task {} ({} of '{}')", k + 1, TaskTypeName(t.type), t.object);
    const scene::SceneObject& x = workspace.Require(t.object, where);
    ProgramStep step;
    step.task = t;
    step.pick = state[x.name];
    const double h = x.HalfHeight();
    double down_z = 0.0;
    switch (t.type) {
      case TaskType::kPickAndPlaceOnTable:
        step.place = t.place_pose;
        step.place.translation().z() = env.table_z_m + h;
        down_z = env.table_z_m;
        break;
      case TaskType::kPickAndPlaceOnObj: {
        const scene::SceneObject& b = workspace.Require(t.target, where);
        const Eigen::Isometry3d pb = state[b.name];
        step.place = pb * t.target_from_object;
        down_z = pb.translation().z() + b.HalfHeight();  // z_f from the contact relation
        step.place.translation().z() = down_z + h;
        break;
      }
      case TaskType::kPegInHole: {
        const scene::SceneObject& c = workspace.Require(t.target, where);
        if (c.shape != scene::Shape::kContainer) Fail("{}: '{}' is not a container", where, c.name);
        const Eigen::Isometry3d pc = state[c.name];
        step.place = pc * t.target_from_object;
        step.place.translation().head<2>() = pc.translation().head<2>();  // on the hole axis
        down_z = pc.translation().z() + c.HalfHeight() - options.insertion_depth_m;
        env.down_z_m[c.name] = down_z;
        step.place.translation().z() = down_z + h;
        break;
      }
    }
    step.place = WithYaw(step.place, scene::Yaw(step.place));
    step.basic = SymbolicDecomposition(t.type);
    auto& b = step.basic;
    b[0].x_m = step.pick.translation().x(), b[0].y_m = step.pick.translation().y();
    b[1].z_m = step.pick.translation().z();
    b[2].yaw_rad = scene::Yaw(step.pick);
    b[4].z_m = env.top_z_m + h;
    b[5].x_m = step.place.translation().x(), b[5].y_m = step.place.translation().y();
    b[6].z_m = down_z + h;
    b[8].z_m = env.top_z_m + h;
    b[9].yaw_rad = scene::Yaw(step.place);
    state[x.name] = step.place;
    program.steps.push_back(step);
  }
  int failures = 0;
  for (const auto& i : issues) failures += IsFailure(i.kind) ? 1 : 0;
  program.summary =
      fmt::format("{} tasks, {} basic tasks{}", program.steps.size(), 10 * program.steps.size(),
                  failures ? fmt::format(", {} failed operation(s)", failures) : "");
  return program;
}

Json ProgramToJson(const Program& p) {
  Json down = Json::object();
  for (const auto& [name, z] : p.environment.down_z_m) down[name] = z;
  Json tasks = Json::array();
  for (size_t k = 0; k < p.steps.size(); ++k) {
    const ProgramStep& s = p.steps[k];
    Json basic = Json::array();
    for (const auto& b : s.basic) {
      Json j = {{"op", std::string(BasicOpName(b.op))}, {"arg", b.arg}};
      switch (b.op) {
        case BasicOp::kMoveXy:
          j["x_m"] = b.x_m, j["y_m"] = b.y_m;
          break;
        case BasicOp::kMoveZ:
          j["z_m"] = b.z_m;
          break;
        case BasicOp::kRotZ:
          j["yaw_rad"] = b.yaw_rad;
          break;
        default:
          j["object"] = s.task.object;
      }
      basic.push_back(j);
    }
    tasks.push_back({{"index", k + 1},
                     {"type", std::string(TaskTypeName(s.task.type))},
                     {"object", s.task.object},
                     {"target", s.task.target},
                     {"grasp_t_s", NsToSeconds(s.task.grasp_t_ns)},
                     {"release_t_s", NsToSeconds(s.task.release_t_ns)},
                     {"demonstrated",
                      {{"pick_pose", PoseToJson(s.task.pick_pose)},
                       {"place_pose", PoseToJson(s.task.place_pose)},
                       {"z_f_m", s.task.z_f_m}}},
                     {"pick_pose", PoseToJson(s.pick)},
                     {"place_pose", PoseToJson(s.place)},
                     {"basic_tasks", basic}});
  }
  Json issues = Json::array();
  for (const auto& i : p.issues) {
    issues.push_back({{"kind", std::string(IssueKindName(i.kind))},
                      {"object", i.object},
                      {"t_s", NsToSeconds(i.t_ns)},
                      {"failure", IsFailure(i.kind)},
                      {"message", i.message}});
  }
  return {{"format", "pbdvr-task-program"},
          {"version", 1},
          {"units", "m, rad"},
          {"session", p.session},
          {"demonstration_scene", p.demonstration_scene},
          {"workspace", p.workspace},
          {"status", p.complete() ? "complete" : "incomplete"},
          {"environment",
           {{"TABLE", p.environment.table_z_m}, {"TOP", p.environment.top_z_m}, {"DOWN", down}}},
          {"tasks", tasks},
          {"issues", issues}};
}

std::string ProgramListing(const Program& p) {
  std::string out =
      fmt::format("pbdvr task program ({}): {} task(s) from {}, workspace {}\n",
                  p.complete() ? "complete" : "INCOMPLETE", p.steps.size(), p.session, p.workspace);
  out += fmt::format("environment: TABLE {:.4f} m, TOP {:.4f} m", p.environment.table_z_m,
                     p.environment.top_z_m);
  for (const auto& [name, z] : p.environment.down_z_m)
    out += fmt::format(", DOWN({}) {:.4f} m", name, z);
  out += "\n";
  for (size_t k = 0; k < p.steps.size(); ++k) {
    const ProgramStep& s = p.steps[k];
    out += fmt::format("\n{}. {}({}{}) demonstrated {:.2f}-{:.2f} s\n", k + 1,
                       TaskTypeName(s.task.type), s.task.object,
                       s.task.target.empty() ? "" : ", " + s.task.target,
                       NsToSeconds(s.task.grasp_t_ns), NsToSeconds(s.task.release_t_ns));
    for (size_t i = 0; i < s.basic.size(); ++i) {
      const BasicTask& b = s.basic[i];
      std::string value;
      if (b.op == BasicOp::kMoveXy) value = fmt::format("x {:.4f} y {:.4f}", b.x_m, b.y_m);
      if (b.op == BasicOp::kMoveZ) value = fmt::format("z {:.4f}", b.z_m);
      if (b.op == BasicOp::kRotZ) value = fmt::format("yaw {:.2f} deg", b.yaw_rad * 180 / M_PI);
      out += fmt::format("  {:2d}  {:<20} {}\n", i + 1, b.Text(), value);
    }
  }
  if (!p.issues.empty()) {
    out += "\nissues:\n";
    for (const auto& i : p.issues) {
      out += fmt::format("  - {}{}: {}\n", IssueKindName(i.kind),
                         IsFailure(i.kind) ? "" : " (note)", i.message);
    }
  }
  return out;
}

}  // namespace pbdvr::task
