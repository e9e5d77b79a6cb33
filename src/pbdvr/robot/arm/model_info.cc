#include "pbdvr/robot/arm/model_info.h"

#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/robot/arm/capsules.h"
#include "pbdvr/robot/arm/kinematics.h"

namespace pbdvr::robot {
namespace {

Json Point(const Eigen::Vector3d& p) { return Json::array({p.x(), p.y(), p.z()}); }

// Joint values within the limits, closure in [0, 1], spread within the gripper's range.
void CheckPosture(const RobotModel& model, const Eigen::VectorXd& q, double closure,
                  double spread_rad) {
  if (q.size() != model.dof()) {
    Fail("{}: {} joint values given, the robot has {}", model.name, q.size(), model.dof());
  }
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& j = model.joints[static_cast<size_t>(i)];
    if (!std::isfinite(q[i])) Fail("{}: joint '{}': value is not finite", model.name, j.name);
    if (q[i] < j.lower - 1e-12 || q[i] > j.upper + 1e-12) {
      Fail("{}: joint '{}': {:.6g} is outside its limits [{:.6g}, {:.6g}]", model.name, j.name,
           q[i], j.lower, j.upper);
    }
  }
  if (!std::isfinite(closure) || closure < 0 || closure > 1) {
    Fail("{}: gripper closure must be in [0, 1]", model.name);
  }
  if (model.gripper &&
      (!std::isfinite(spread_rad) || spread_rad < model.gripper->spread_lower_rad - 1e-12 ||
       spread_rad > model.gripper->spread_upper_rad + 1e-12)) {
    Fail("{}: gripper spread must be within [{:.6g}, {:.6g}] rad", model.name,
         model.gripper->spread_lower_rad, model.gripper->spread_upper_rad);
  }
}

Json JointsInfo(const RobotModel& model) {
  Json joints = Json::array();
  for (const Joint& joint : model.joints) {
    joints.push_back({{"name", joint.name},
                      {"type", joint.prismatic ? "prismatic" : "revolute"},
                      {"lower", joint.lower},
                      {"upper", joint.upper},
                      {"max_velocity", joint.max_velocity},
                      {"link_radius_m", joint.link_radius_m},
                      {"axis", Point(joint.axis)},
                      {"parent_from_origin", PoseToJson(joint.parent_from_origin)},
                      {"origin_from_child", PoseToJson(joint.origin_from_child)}});
  }
  return joints;
}

// The gripper's entry of the JSON (fingertips in the base frame) and its part of the summary.
std::string DescribeGripper(const RobotModel& model, const Eigen::VectorXd& q, double closure,
                            double spread_rad, Json* j) {
  const Gripper& gripper = *model.gripper;
  // A copy: a reference into LinkFrames' returned vector dangled once the statement ended.
  const Eigen::Isometry3d flange = LinkFrames(model, q)[static_cast<size_t>(model.dof())];
  Json tips = Json::array();
  for (const auto& t : FingerTips(gripper, closure, spread_rad)) tips.push_back(Point(flange * t));
  (*j)["gripper"] = {{"name", gripper.name},
                     {"kind", gripper.kind},
                     {"closure", closure},
                     {"spread_rad", spread_rad},
                     {"max_opening_m", gripper.max_opening_m},
                     {"fingertip_span_m", FingertipSpan(gripper, closure, spread_rad)},
                     {"fingertips", tips}};
  return fmt::format(
      "; gripper {} ({} fingers, max opening {:.4f} m, span {:.4f} m at closure {:.2f})",
      gripper.name, gripper.fingers.size(), gripper.max_opening_m,
      FingertipSpan(gripper, closure, spread_rad), closure);
}

}  // namespace

ModelInfo DescribeModel(const RobotModel& model, const Eigen::VectorXd& q, double closure,
                        double spread_rad) {
  CheckPosture(model, q, closure, spread_rad);
  ModelInfo info;
  Json& j = info.json;
  j["robot"] = model.name;
  j["source"] = model.source;
  j["dof"] = model.dof();
  j["joints"] = JointsInfo(model);
  j["q"] = std::vector<double>(q.data(), q.data() + q.size());
  Json frames = Json::array();
  for (const auto& f : LinkFrames(model, q)) frames.push_back(PoseToJson(f));
  j["link_frames"] = frames;  // base_from_link_0..dof, then base_from_tool
  const Eigen::Isometry3d tool = ForwardKinematics(model, q);
  j["base_from_tool"] = PoseToJson(tool);
  Json capsules = Json::array();
  for (const Capsule& c : RobotCapsules(model, q, closure, spread_rad)) {
    capsules.push_back(
        {{"part", c.part}, {"a", Point(c.a_m)}, {"b", Point(c.b_m)}, {"radius", c.radius_m}});
  }
  j["capsules"] = capsules;
  const std::string gripper_text =
      model.gripper ? DescribeGripper(model, q, closure, spread_rad, &j) : std::string();
  const Eigen::Vector3d p = tool.translation();
  info.summary =
      fmt::format("{}: {} joints, tool at ({:.4f}, {:.4f}, {:.4f}) m, {} capsules{}", model.name,
                  model.dof(), p.x(), p.y(), p.z(), capsules.size(), gripper_text);
  return info;
}

}  // namespace pbdvr::robot
