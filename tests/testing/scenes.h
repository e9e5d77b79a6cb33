#pragma once
// Scenes built in code for the tests (header-only: include it from tests that link
// pbdvr_scene; poses.h needs Eigen only). Object frames as in pbdvr/scene/scene.h.

#include <string>

#include <Eigen/Geometry>

#include "pbdvr/scene/scene.h"
#include "testing/poses.h"

namespace pbdvr::testing {

// A table plane of extent x_m by y_m with its surface at height z_m.
inline scene::SceneObject Table(double z_m, double x_m, double y_m) {
  scene::SceneObject t;
  t.name = "table";
  t.role = scene::Role::kTable;
  t.shape = scene::Shape::kPlane;
  t.size_m = {x_m, y_m, 0.0};
  t.world_from_object = At(0, 0, z_m);
  return t;
}

// A box of full extents `size` centred at `centre`.
inline scene::SceneObject Box(const std::string& name, const Eigen::Vector3d& size,
                              const Eigen::Vector3d& centre,
                              scene::Role role = scene::Role::kGraspable,
                              const std::string& colour = "grey") {
  scene::SceneObject o;
  o.name = name;
  o.role = role;
  o.size_m = size;
  o.colour = colour;
  o.world_from_object = At(centre.x(), centre.y(), centre.z());
  return o;
}

inline scene::Scene MakeScene(const std::string& name, std::vector<scene::SceneObject> objects) {
  scene::Scene s;
  s.name = name;
  s.source = name + ".json";
  s.objects = std::move(objects);
  return s;
}

// A table at z = 0.7 with two 5 cm boxes, red at (0.1, 0) and blue at (-0.2, 0.1).
inline scene::Scene TwoBoxes() {
  const Eigen::Vector3d cube(0.05, 0.05, 0.05);
  scene::Scene s = MakeScene(
      "two-boxes",
      {Table(0.7, 1.2, 0.8), Box("red", cube, {0.1, 0.0, 0.725}, scene::Role::kGraspable, "red"),
       Box("blue", cube, {-0.2, 0.1, 0.725}, scene::Role::kGraspable, "blue")});
  s.source = "test";
  return s;
}

// TwoBoxes with a peg (cylinder r 1 cm, 6 cm high) at (0, -0.2) and a 10 cm container with a
// 1.5 cm hole 4 cm deep at (0.3, 0.2): the demonstration scene of the task tests.
inline scene::Scene Blocks() {
  scene::Scene s = TwoBoxes();
  s.name = "blocks";
  s.source = "blocks";
  scene::SceneObject peg;
  peg.name = "peg";
  peg.shape = scene::Shape::kCylinder;
  peg.size_m = {0.01, 0.01, 0.06};
  peg.world_from_object = At(0, -0.2, 0.73);
  scene::SceneObject box;
  box.name = "box";
  box.role = scene::Role::kContainer;
  box.shape = scene::Shape::kContainer;
  box.size_m = {0.1, 0.1, 0.06};
  box.hole_radius_m = 0.015;
  box.hole_depth_m = 0.04;
  box.world_from_object = At(0.3, 0.2, 0.73);
  s.objects.push_back(peg);
  s.objects.push_back(box);
  return s;
}

}  // namespace pbdvr::testing
