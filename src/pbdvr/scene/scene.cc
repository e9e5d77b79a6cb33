#include "pbdvr/scene/scene.h"

#include <cmath>
#include <set>
#include <utility>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"

namespace pbdvr::scene {
namespace {

constexpr std::string_view kRoles[] = {"graspable", "obstacle", "container", "table"};
constexpr std::string_view kShapes[] = {"box", "cylinder", "sphere", "container", "plane"};

double SizeField(const Json& size, const char* key, const std::string& where, bool required) {
  if (!size.contains(key)) {
    if (required) Fail("{}: size needs '{}'", where, key);
    return 0.0;
  }
  const Json& v = size.at(key);
  if (!v.is_number()) Fail("{}: size '{}' is not a number", where, key);
  const double x = v.get<double>();
  if (!std::isfinite(x) || x < 0.0 || (required && x == 0.0)) {
    Fail("{}: size '{}' must be a positive finite length (m), got {}", where, key, x);
  }
  return x;
}

void Validate(const SceneObject& o, const std::string& where) {
  if (o.name.empty()) Fail("{}: object without a name", where);
  if (o.shape == Shape::kPlane && o.role != Role::kTable) {
    Fail("{}: a plane must have role 'table'", where);
  }
  if (o.role == Role::kTable && o.shape != Shape::kPlane) {
    Fail("{}: the table must have shape 'plane'", where);
  }
  if (o.role == Role::kContainer && o.shape != Shape::kContainer) {
    Fail("{}: a container must have shape 'container'", where);
  }
  if (o.shape == Shape::kContainer) {
    if (!(o.hole_radius_m > 0.0) || !(o.hole_depth_m > 0.0)) {
      Fail("{}: a container needs a positive 'hole_radius' and 'hole_depth'", where);
    }
    if (o.hole_radius_m >= 0.5 * std::min(o.size_m.x(), o.size_m.y())) {
      Fail("{}: the hole (radius {} m) does not fit in the container", where, o.hole_radius_m);
    }
    if (o.hole_depth_m >= o.size_m.z()) {
      Fail("{}: the hole depth {} m is not less than the container height", where, o.hole_depth_m);
    }
  }
  if (!o.world_from_object.matrix().allFinite()) Fail("{}: pose is not finite", where);
}

Json SizeJson(const SceneObject& o) {
  Json s = Json::object();
  switch (o.shape) {
    case Shape::kBox:
      s = {{"x", o.size_m.x()}, {"y", o.size_m.y()}, {"z", o.size_m.z()}};
      break;
    case Shape::kContainer:
      s = {{"x", o.size_m.x()},
           {"y", o.size_m.y()},
           {"z", o.size_m.z()},
           {"hole_radius", o.hole_radius_m},
           {"hole_depth", o.hole_depth_m}};
      break;
    case Shape::kCylinder:
      s = {{"radius", o.size_m.x()}, {"height", o.size_m.z()}};
      break;
    case Shape::kSphere:
      s = {{"radius", o.size_m.x()}};
      break;
    case Shape::kPlane:
      s = {{"x", o.size_m.x()}, {"y", o.size_m.y()}};
      break;
  }
  return s;
}

void ParseSize(SceneObject& o, const Json& size, const std::string& where) {
  if (!size.is_object()) Fail("{}: 'size' must be an object", where);
  switch (o.shape) {
    case Shape::kBox:
      o.size_m = {SizeField(size, "x", where, true), SizeField(size, "y", where, true),
                  SizeField(size, "z", where, true)};
      break;
    case Shape::kContainer:
      o.size_m = {SizeField(size, "x", where, true), SizeField(size, "y", where, true),
                  SizeField(size, "z", where, true)};
      o.hole_radius_m = SizeField(size, "hole_radius", where, true);
      o.hole_depth_m = SizeField(size, "hole_depth", where, true);
      break;
    case Shape::kCylinder: {
      const double r = SizeField(size, "radius", where, true);
      o.size_m = {r, r, SizeField(size, "height", where, true)};
      break;
    }
    case Shape::kSphere: {
      const double r = SizeField(size, "radius", where, true);
      o.size_m = {r, r, r};
      break;
    }
    case Shape::kPlane:
      o.size_m = {SizeField(size, "x", where, false), SizeField(size, "y", where, false), 0.0};
      break;
  }
}

template <size_t N>
int IndexOf(const std::string_view (&names)[N], const std::string& value) {
  for (size_t i = 0; i < N; ++i) {
    if (names[i] == value) return static_cast<int>(i);
  }
  return -1;
}

void CheckScene(const Scene& s) {
  std::set<std::string> names;
  int tables = 0;
  for (const auto& o : s.objects) {
    if (!names.insert(o.name).second) Fail("{}: object name '{}' is used twice", s.source, o.name);
    tables += o.role == Role::kTable ? 1 : 0;
  }
  if (tables == 0) Fail("{}: the scene has no table (an object with role 'table')", s.source);
  if (tables > 1) Fail("{}: the scene has {} tables; exactly one is needed", s.source, tables);
}

}  // namespace

std::string_view RoleName(Role role) { return kRoles[static_cast<int>(role)]; }
std::string_view ShapeName(Shape shape) { return kShapes[static_cast<int>(shape)]; }

SceneObject MakeObject(std::string name, Role role, Shape shape, const Eigen::Vector3d& size_m,
                       const Eigen::Isometry3d& world_from_object, std::string colour) {
  SceneObject o;
  o.name = std::move(name);
  o.role = role;
  o.shape = shape;
  o.size_m = size_m;
  o.colour = std::move(colour);
  o.world_from_object = world_from_object;
  return o;
}

SceneObject MakeObject(std::string name, Role role, Shape shape, const Eigen::Vector3d& size_m,
                       const Eigen::Vector3d& centre_m, std::string colour) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = centre_m;
  return MakeObject(std::move(name), role, shape, size_m, pose, std::move(colour));
}

double SceneObject::HalfHeight() const {
  switch (shape) {
    case Shape::kBox:
    case Shape::kContainer:
    case Shape::kCylinder:
      return 0.5 * size_m.z();
    case Shape::kSphere:
      return size_m.x();
    case Shape::kPlane:
      return 0.0;
  }
  return 0.0;
}

Eigen::Vector2d SceneObject::HalfFootprint() const {
  switch (shape) {
    case Shape::kBox:
    case Shape::kContainer:
      return 0.5 * size_m.head<2>();
    case Shape::kCylinder:
    case Shape::kSphere:
      return {size_m.x(), size_m.x()};
    case Shape::kPlane:
      return 0.5 * size_m.head<2>();
  }
  return Eigen::Vector2d::Zero();
}

const SceneObject* Scene::Find(std::string_view n) const {
  for (const auto& o : objects) {
    if (o.name == n) return &o;
  }
  return nullptr;
}

const SceneObject& Scene::Require(std::string_view n, std::string_view context) const {
  if (const SceneObject* o = Find(n)) return *o;
  std::string have;
  for (const auto& o : objects) have += (have.empty() ? "" : ", ") + o.name;
  Fail("{}: unknown object '{}' (scene {} has: {})", context, n, source, have);
}

const SceneObject& Scene::Table() const {
  for (const auto& o : objects) {
    if (o.role == Role::kTable) return o;
  }
  Fail("{}: the scene has no table (an object with role 'table')", source);
}

Scene SceneFromJson(const Json& j, const std::string& source) {
  if (!j.is_object()) Fail("{}: a scene must be a JSON object", source);
  Scene s;
  s.source = source;
  if (j.contains("name") && j.at("name").is_string()) s.name = j.at("name").get<std::string>();
  const Json& objects = JsonRequire(j, "objects", source);
  if (!objects.is_array()) Fail("{}: 'objects' must be an array", source);
  for (size_t i = 0; i < objects.size(); ++i) {
    const Json& oj = objects[i];
    std::string where = fmt::format("{}: objects[{}]", source, i);
    if (!oj.is_object()) Fail("{}: must be an object", where);
    SceneObject o;
    if (!oj.contains("name") || !oj.at("name").is_string()) Fail("{}: needs a 'name'", where);
    o.name = oj.at("name").get<std::string>();
    where += " '" + o.name + "'";
    auto text = [&](const char* key) {
      if (!oj.contains(key) || !oj.at(key).is_string()) Fail("{}: needs a string '{}'", where, key);
      return oj.at(key).get<std::string>();
    };
    const std::string role = text("role"), shape = text("shape");
    const int r = IndexOf(kRoles, role), sh = IndexOf(kShapes, shape);
    if (r < 0) Fail("{}: unknown role '{}' (graspable, obstacle, container, table)", where, role);
    if (sh < 0) {
      Fail("{}: unknown shape '{}' (box, cylinder, sphere, container, plane)", where, shape);
    }
    o.role = static_cast<Role>(r);
    o.shape = static_cast<Shape>(sh);
    ParseSize(o, oj.contains("size") ? oj.at("size") : Json::object(), where);
    if (oj.contains("colour")) o.colour = text("colour");
    if (oj.contains("pose")) o.world_from_object = PoseFromJson(oj.at("pose"), where);
    Validate(o, where);
    s.objects.push_back(o);
  }
  CheckScene(s);
  return s;
}

Scene ReadScene(const std::string& path) { return SceneFromJson(ReadJsonFile(path), path); }

Json SceneToJson(const Scene& s) {
  Json objects = Json::array();
  for (const auto& o : s.objects) {
    objects.push_back({{"name", o.name},
                       {"role", std::string(RoleName(o.role))},
                       {"shape", std::string(ShapeName(o.shape))},
                       {"size", SizeJson(o)},
                       {"colour", o.colour},
                       {"pose", PoseToJson(o.world_from_object)}});
  }
  return {{"name", s.name}, {"units", "m"}, {"objects", objects}};
}

void WriteScene(const std::string& path, const Scene& scene) {
  WriteJsonFile(path, SceneToJson(scene));
}

std::vector<session::ObjectInfo> ToSessionObjects(const Scene& s) {
  std::vector<session::ObjectInfo> out;
  for (const auto& o : s.objects) {
    session::ObjectInfo info;
    info.name = o.name;
    info.role = std::string(RoleName(o.role));
    info.shape = std::string(ShapeName(o.shape));
    Json size = SizeJson(o);
    size["colour"] = o.colour;
    info.size_json = size.dump();
    info.initial_pose = o.world_from_object;
    out.push_back(info);
  }
  return out;
}

Scene SceneFromSessionObjects(const std::vector<session::ObjectInfo>& objects,
                              const std::string& source) {
  Json j;
  j["name"] = source;
  j["objects"] = Json::array();
  for (const auto& info : objects) {
    Json size;
    try {
      size = Json::parse(info.size_json);
    } catch (const std::exception& e) {
      Fail("{}: object '{}': size_json is not JSON: {}", source, info.name, e.what());
    }
    Json o = {{"name", info.name},
              {"role", info.role},
              {"shape", info.shape},
              {"pose", PoseToJson(info.initial_pose)}};
    if (size.is_object() && size.contains("colour")) {
      o["colour"] = size["colour"];
      size.erase("colour");
    }
    o["size"] = size;
    j["objects"].push_back(o);
  }
  return SceneFromJson(j, source);
}

double Yaw(const Eigen::Isometry3d& p) {
  const Eigen::Vector3d x = p.linear().col(0);
  return std::atan2(x.y(), x.x());
}

double Tilt(const Eigen::Isometry3d& p) {
  const double c = std::clamp(p.linear().col(2).z(), -1.0, 1.0);
  return std::acos(c);
}

}  // namespace pbdvr::scene
