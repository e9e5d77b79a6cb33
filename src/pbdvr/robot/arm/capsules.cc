#include "pbdvr/robot/arm/capsules.h"

#include <algorithm>

#include <fmt/format.h>

#include "pbdvr/robot/arm/kinematics.h"

namespace pbdvr::robot {

std::vector<Capsule> RobotCapsules(const RobotModel& model, const Eigen::VectorXd& q) {
  const double spread = model.gripper ? model.gripper->default_spread_rad : 0.0;
  return RobotCapsules(model, q, 0.0, spread);
}

std::vector<Capsule> RobotCapsules(const RobotModel& model, const Eigen::VectorXd& q,
                                   double gripper_closure, double spread_rad) {
  const auto frames = LinkFrames(model, q);
  const size_t n = model.joints.size();
  // Joint origins in the base frame, then the flange: for a DH joint the origin is its link
  // frame, for a URDF joint the <origin> on the parent link.
  std::vector<Eigen::Vector3d> points;
  points.reserve(n + 1);
  for (size_t i = 0; i < n; ++i) {
    points.push_back((frames[i] * model.joints[i].parent_from_origin).translation());
  }
  points.push_back(frames[n].translation());
  // A bare arm's tool (flange_from_tool) is a stub of the last link's radius; a gripper
  // replaces it with its own palm and fingers.
  if (!model.gripper) points.push_back(frames[n + 1].translation());
  std::vector<Capsule> out;
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    Capsule c;
    c.a_m = points[i];
    c.b_m = points[i + 1];
    c.radius_m = model.joints[std::min(i, n - 1)].link_radius_m;
    if ((c.b_m - c.a_m).norm() < 1e-9 || c.radius_m <= 0) continue;
    c.part = fmt::format("link {}", i + 1);
    c.may_touch_support = i < 2;
    out.push_back(std::move(c));
  }
  if (model.gripper) {
    const Eigen::Isometry3d& base_from_flange = frames[n];
    for (const GripperSegment& s : GripperSegments(*model.gripper, gripper_closure, spread_rad)) {
      Capsule c;
      c.a_m = base_from_flange * s.a_m;
      c.b_m = base_from_flange * s.b_m;
      c.radius_m = s.radius_m;
      c.part = s.part;
      out.push_back(std::move(c));
    }
  }
  return out;
}

}  // namespace pbdvr::robot
