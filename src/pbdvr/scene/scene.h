#pragma once
// The virtual scene of a demonstration (thesis 3.1.6, the "block world"): a table plane and
// boxes, cylinders, spheres and containers with a hole, each with a name (the label the robot
// program refers to), a role, a size, a colour and an initial pose. Scene files are JSON
// (format in datasets/README.md, "Scene files"); sessions hold the same objects in their
// `objects` table.
//
// Object frames: the origin is the centre of the solid (box, cylinder, sphere, container outer
// box), z is the cylinder axis / container hole axis. The table frame is a point on the table
// surface with z the upward normal.

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>

#include "pbdvr/session/session.h"

namespace pbdvr::scene {

enum class Role { kGraspable, kObstacle, kContainer, kTable };
enum class Shape { kBox, kCylinder, kSphere, kContainer, kPlane };

std::string_view RoleName(Role role);
std::string_view ShapeName(Shape shape);

struct SceneObject {
  std::string name;
  Role role = Role::kGraspable;
  Shape shape = Shape::kBox;
  // box and container: full extents x, y, z; cylinder: radius, radius, height; sphere: r, r, r;
  // plane: table extent x, y (0 = unbounded), z unused.
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  double hole_radius_m = 0.0;  // container only: cylindrical hole from the top, on the z axis
  double hole_depth_m = 0.0;
  std::string colour = "grey";                                          // a name or "#rrggbb"
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();  // initial pose

  // Distance from the centre to the bottom face along the object's z axis (0 for the plane).
  double HalfHeight() const;
  // Half extents of the footprint in the object's x and y (cylinder/sphere: its radius).
  Eigen::Vector2d HalfFootprint() const;
  bool movable() const { return role == Role::kGraspable; }
};

// An object with the given fields, the rest defaulted (a container's hole is the caller's to
// set): the one builder of scenes made in code (synth generators, report chapters).
SceneObject MakeObject(std::string name, Role role, Shape shape, const Eigen::Vector3d& size_m,
                       const Eigen::Isometry3d& world_from_object, std::string colour);
// The same with an upright pose: the object's centre at `centre_m`, its axes the world's.
SceneObject MakeObject(std::string name, Role role, Shape shape, const Eigen::Vector3d& size_m,
                       const Eigen::Vector3d& centre_m, std::string colour);

struct Scene {
  std::string name;
  std::string source;  // file it came from, for messages
  std::vector<SceneObject> objects;

  const SceneObject* Find(std::string_view name) const;
  // Throws pbdvr::Error "<context>: unknown object 'X' (scene has: ...)".
  const SceneObject& Require(std::string_view name, std::string_view context) const;
  // The table (the one object with role table); throws when the scene has none.
  const SceneObject& Table() const;
  double table_z_m() const { return Table().world_from_object.translation().z(); }
};

// Parses and validates a scene (unique names, exactly one table, positive finite sizes, a hole
// that fits its container, known roles and shapes); errors name the source and the object.
Scene SceneFromJson(const nlohmann::json& j, const std::string& source);
Scene ReadScene(const std::string& path);
nlohmann::json SceneToJson(const Scene& scene);
void WriteScene(const std::string& path, const Scene& scene);

// Session `objects` rows (the colour and hole travel in size_json) and back.
std::vector<session::ObjectInfo> ToSessionObjects(const Scene& scene);
Scene SceneFromSessionObjects(const std::vector<session::ObjectInfo>& objects,
                              const std::string& source);

// Yaw of an object's x axis about the world z axis (rad, in (-pi, pi]).
double Yaw(const Eigen::Isometry3d& world_from_object);
// Angle between the object's z axis and the world z axis (rad).
double Tilt(const Eigen::Isometry3d& world_from_object);

}  // namespace pbdvr::scene
