#pragma once
// Poses for the tests (header-only, Eigen only).

#include <Eigen/Geometry>

namespace pbdvr::testing {

// The pose at (x, y, z) turned by `yaw` about the world z axis.
inline Eigen::Isometry3d At(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

}  // namespace pbdvr::testing
