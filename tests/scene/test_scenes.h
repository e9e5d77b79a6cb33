#pragma once
// Small scenes built in code for the scene tests.

#include "pbdvr/scene/scene.h"

namespace pbdvr::scene::testing {

inline Eigen::Isometry3d At(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

// A table at z = 0.7 with one 5 cm box and a second box.
inline Scene TwoBoxes() {
  Scene s;
  s.name = "two-boxes";
  s.source = "test";
  SceneObject table;
  table.name = "table";
  table.role = Role::kTable;
  table.shape = Shape::kPlane;
  table.size_m = {1.2, 0.8, 0.0};
  table.world_from_object = At(0, 0, 0.7);
  SceneObject a;
  a.name = "red";
  a.size_m = {0.05, 0.05, 0.05};
  a.colour = "red";
  a.world_from_object = At(0.1, 0.0, 0.725);
  SceneObject b = a;
  b.name = "blue";
  b.colour = "blue";
  b.world_from_object = At(-0.2, 0.1, 0.725);
  s.objects = {table, a, b};
  return s;
}

}  // namespace pbdvr::scene::testing
