#include "pbdvr/hand/postures.h"

#include <algorithm>
#include <cmath>

#include "pbdvr/core/error.h"

namespace pbdvr::hand {
namespace {

Eigen::Matrix3d FrameFrom(const Eigen::Vector3d& x_dir, const Eigen::Vector3d& z_hint) {
  const Eigen::Vector3d x = x_dir.normalized();
  Eigen::Vector3d z = z_hint - z_hint.dot(x) * x;
  if (z.norm() < 1e-9) z = x.unitOrthogonal();
  z.normalize();
  Eigen::Matrix3d m;
  m.col(0) = x;
  m.col(1) = z.cross(x);
  m.col(2) = z;
  return m;
}

}  // namespace

HandJoints PinchPosture(double c) {
  c = std::clamp(c, 0.0, 1.0);
  HandJoints j;
  // Both ends found by a grid search over the model: open, the tips are 13 cm apart; closed,
  // they meet about 6 cm below the palm; the distance falls monotonically in between.
  j.thumb_rotation = 0.2;
  j.thumb_abduction = 0.2 - 0.6 * c;
  j.thumb_mcp = -0.2 + 1.3 * c;
  j.thumb_ip = -0.2 + 1.1 * c;
  j.flexion[0] = {0.2 + 0.9 * c, 0.2 + 1.1 * c, 0.1 + 0.55 * c};
  for (int f = 1; f < 4; ++f) j.flexion[f] = {1.4, 1.6, 1.0};  // middle, ring, pinky tucked in
  return j;
}

double PinchTipDistance(const HandModel& model, double closure) {
  const HandPose p = model.PoseInPalm(PinchPosture(closure));
  return (p.world_from_fingertip[1].translation() - p.world_from_fingertip[0].translation()).norm();
}

Eigen::Isometry3d ReceiverForClosure(const HandModel& model, double closure,
                                     const Eigen::Vector3d& grasp_point_world,
                                     const Eigen::Vector3d& grip_axis_world) {
  const HandPose p = model.Pose(PinchPosture(closure), Eigen::Isometry3d::Identity());
  const Eigen::Vector3d thumb = p.world_from_fingertip[0].translation();
  const Eigen::Vector3d index = p.world_from_fingertip[1].translation();
  const Eigen::Vector3d mid = 0.5 * (thumb + index);
  const Eigen::Vector3d palm_centre = p.Find("palm")->world_from_segment.translation();
  // Receiver-frame axes: x along thumb->index, z from the tips towards the palm.
  const Eigen::Matrix3d receiver_axes = FrameFrom(index - thumb, palm_centre - mid);
  const Eigen::Matrix3d world_axes = FrameFrom(grip_axis_world, Eigen::Vector3d::UnitZ());
  Eigen::Isometry3d world_from_receiver = Eigen::Isometry3d::Identity();
  world_from_receiver.linear() = world_axes * receiver_axes.transpose();
  world_from_receiver.translation() = grasp_point_world - world_from_receiver.linear() * mid;
  return world_from_receiver;
}

PinchPlacement PlacePinch(const HandModel& model, const Eigen::Vector3d& grasp_point_world,
                          const Eigen::Vector3d& grip_axis_world, double width_m,
                          double squeeze_m) {
  const auto& d = model.reference();
  const double s = model.options().scale;
  const double target = width_m + s * (d.radius_m[0] + d.radius_m[1]) - squeeze_m;
  double lo = 0.0, hi = 1.0;
  if (PinchTipDistance(model, lo) < target || PinchTipDistance(model, hi) > target) {
    Fail("pinch: an object {} m wide is beyond the hand's pinch range", width_m);
  }
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (PinchTipDistance(model, mid) > target ? lo : hi) = mid;
  }
  PinchPlacement out;
  out.closure = 0.5 * (lo + hi);
  out.joints = PinchPosture(out.closure);
  out.world_from_receiver =
      ReceiverForClosure(model, out.closure, grasp_point_world, grip_axis_world);
  return out;
}

}  // namespace pbdvr::hand
