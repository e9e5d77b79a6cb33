#pragma once
// Constructed hand postures for tests and synthetic demonstrations: a precision pinch family
// (thumb opposed to the index, the other fingers tucked in) and the receiver pose that puts the
// two fingertips on either side of a grasp point.

#include <Eigen/Geometry>

#include "pbdvr/hand/hand_model.h"

namespace pbdvr::hand {

// closure 0 = open hand (tips about 13 cm apart), 1 = tips pressed together; joints interpolate
// linearly in between, so the tip distance falls monotonically with closure.
HandJoints PinchPosture(double closure);

// Distance between the thumb and index tip centres for a closure (receiver frame, any pose).
double PinchTipDistance(const HandModel& model, double closure);

struct PinchPlacement {
  double closure = 0.0;
  HandJoints joints;
  Eigen::Isometry3d world_from_receiver = Eigen::Isometry3d::Identity();
};

// The closure whose tip capsules squeeze an object of `width_m` along the grip axis by
// `squeeze_m` (tip-centre distance = width + thumb radius + index radius - squeeze), and the
// receiver pose that puts the tips' midpoint at `grasp_point_world`, the thumb-to-index line
// along `grip_axis_world` and the palm above the tips (towards +z of the world). Throws
// pbdvr::Error when the width is beyond the pinch's reach.
PinchPlacement PlacePinch(const HandModel& model, const Eigen::Vector3d& grasp_point_world,
                          const Eigen::Vector3d& grip_axis_world, double width_m,
                          double squeeze_m = 0.001);

// The receiver pose that puts the tips of posture `closure` at the same place and axes as
// `placement` would for its own closure: used to open or close the hand in place.
Eigen::Isometry3d ReceiverForClosure(const HandModel& model, double closure,
                                     const Eigen::Vector3d& grasp_point_world,
                                     const Eigen::Vector3d& grip_axis_world);

}  // namespace pbdvr::hand
