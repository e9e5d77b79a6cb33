#include "pbdvr/robot/mobile/floor_map.h"

#include <cmath>
#include <filesystem>
#include <limits>

// Boost 1.74's get_rescale_policy leaves its factor unset for an empty geometry, and GCC 12
// reports that (-Wmaybe-uninitialized) once it is inlined into is_valid and covered_by here;
// every polygon here has at least 3 vertices (checked when read). Silenced for these headers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#pragma GCC diagnostic pop

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"

namespace pbdvr::robot {
namespace bg = boost::geometry;
namespace {

using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint>;

BPolygon ToBoost(const Polygon2& polygon) {
  BPolygon out;
  for (const auto& v : polygon) bg::append(out.outer(), BPoint(v.x(), v.y()));
  if (!polygon.empty()) bg::append(out.outer(), BPoint(polygon[0].x(), polygon[0].y()));
  bg::correct(out);  // orientation and closure as the polygon type expects
  return out;
}

double FiniteNumber(const Json& v, const std::string& where) {
  if (!v.is_number()) Fail("{}: must be a number", where);
  const double x = v.get<double>();
  if (!std::isfinite(x)) Fail("{}: is not finite", where);
  return x;
}

std::string Name(const Json& j, const std::string& where) {
  if (!j.contains("name") || !j["name"].is_string() || j["name"].get<std::string>().empty()) {
    Fail("{}.name: must be a non-empty string", where);
  }
  return j["name"].get<std::string>();
}

Polygon2 ParsePolygon(const Json& j, const std::string& where) {
  if (!j.contains("polygon") || !j["polygon"].is_array()) {
    Fail("{}.polygon: must be a list of [x, y] vertices", where);
  }
  const Json& list = j["polygon"];
  if (list.size() < 3) Fail("{}.polygon: needs at least 3 vertices, has {}", where, list.size());
  Polygon2 polygon;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string w = fmt::format("{}.polygon[{}]", where, i);
    if (!list[i].is_array() || list[i].size() != 2) Fail("{}: must be [x, y]", w);
    polygon.emplace_back(FiniteNumber(list[i][0], w + "[0]"), FiniteNumber(list[i][1], w + "[1]"));
  }
  const BPolygon b = ToBoost(polygon);
  std::string why;
  if (!bg::is_valid(b, why)) Fail("{}.polygon: not a simple polygon ({})", where, why);
  if (bg::area(b) < 1e-9) Fail("{}.polygon: has no area", where);
  return polygon;
}

std::vector<double> Numbers(const Json& j, const std::string& where, size_t min_size,
                            size_t max_size) {
  if (!j.is_array() || j.size() < min_size || j.size() > max_size) {
    Fail("{}: must be a list of {} to {} numbers", where, min_size, max_size);
  }
  std::vector<double> v;
  for (size_t i = 0; i < j.size(); ++i) {
    v.push_back(FiniteNumber(j[i], fmt::format("{}[{}]", where, i)));
  }
  return v;
}

const Json& List(const Json& j, const std::string& key, const std::string& source) {
  static const Json empty = Json::array();
  if (!j.contains(key)) return empty;
  if (!j[key].is_array()) Fail("{}: '{}' must be a list", source, key);
  return j[key];
}

}  // namespace

const MapTable* FloorMap::FindTable(const std::string& n) const {
  for (const auto& t : tables) {
    if (t.name == n) return &t;
  }
  return nullptr;
}

const MapRegion* FloorMap::FindRegion(const std::string& n) const {
  for (const auto& r : regions) {
    if (r.name == n) return &r;
  }
  return nullptr;
}

const MapTable& FloorMap::TableInRegion(const std::string& region_name) const {
  const MapRegion* region = FindRegion(region_name);
  if (!region) {
    std::string names;
    for (const auto& r : regions) names += (names.empty() ? "" : ", ") + r.name;
    Fail("{}: unknown region '{}' (regions: {})", source, region_name, names);
  }
  for (const auto& t : tables) {
    if (PolygonContains(region->polygon, Centroid(t.polygon))) return t;
  }
  Fail("{}: region '{}' holds no table to release the object on", source, region_name);
}

const MapObject* FloorMap::FindObject(const std::string& n, const MapTable** table) const {
  for (const auto& t : tables) {
    for (const auto& o : t.objects) {
      if (o.name == n) {
        if (table) *table = &t;
        return &o;
      }
    }
  }
  return nullptr;
}

std::vector<std::string> FloorMap::ObjectNames() const {
  std::vector<std::string> names;
  for (const auto& t : tables) {
    for (const auto& o : t.objects) names.push_back(o.name);
  }
  return names;
}

Eigen::Vector4d FloorMap::Bounds() const {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector4d b(inf, inf, -inf, -inf);
  auto grow = [&b](const Polygon2& polygon) {
    for (const auto& v : polygon) {
      b[0] = std::min(b[0], v.x()), b[1] = std::min(b[1], v.y());
      b[2] = std::max(b[2], v.x()), b[3] = std::max(b[3], v.y());
    }
  };
  for (const auto& w : walls) grow(w.polygon);
  for (const auto& t : tables) grow(t.polygon);
  for (const auto& r : regions) grow(r.polygon);
  return b;
}

namespace {

// objects[k] of table `t` (still being read) of `map`.
MapObject ParseMapObject(const Json& oj, const std::string& ow, const FloorMap& map,
                         const MapTable& t) {
  if (!oj.is_object()) Fail("{}: must be an object", ow);
  MapObject o;
  o.name = Name(oj, ow);
  if (map.FindObject(o.name) || std::any_of(t.objects.begin(), t.objects.end(),
                                            [&](const auto& x) { return x.name == o.name; })) {
    Fail("{}.name: object '{}' defined twice", ow, o.name);
  }
  if (oj.contains("size")) {
    const auto s = Numbers(oj["size"], ow + ".size", 3, 3);
    o.size_m = Eigen::Vector3d(s[0], s[1], s[2]);
    if ((o.size_m.array() <= 0).any()) Fail("{}.size: must be positive", ow);
  }
  if (!oj.contains("position")) Fail("{}.position: missing", ow);
  const auto p = Numbers(oj["position"], ow + ".position", 2, 3);
  // [x, y] stands the object on the table top.
  o.position_m =
      Eigen::Vector3d(p[0], p[1], p.size() == 3 ? p[2] : t.height_m + 0.5 * o.size_m.z());
  if (!PolygonContains(t.polygon, o.position_m.head<2>())) {
    Fail("{}.position: ({}, {}) is not on table '{}'", ow, p[0], p[1], t.name);
  }
  return o;
}

MapTable ParseMapTable(const Json& tj, const std::string& where, const FloorMap& map) {
  if (!tj.is_object()) Fail("{}: must be an object", where);
  MapTable t;
  t.name = Name(tj, where);
  if (map.FindTable(t.name)) Fail("{}.name: table '{}' defined twice", where, t.name);
  t.polygon = ParsePolygon(tj, where);
  if (!tj.contains("height_m")) Fail("{}.height_m: missing", where);
  t.height_m = FiniteNumber(tj["height_m"], where + ".height_m");
  if (t.height_m <= 0) Fail("{}.height_m: must be positive", where);
  const Json& objects = List(tj, "objects", where);
  for (size_t k = 0; k < objects.size(); ++k) {
    t.objects.push_back(
        ParseMapObject(objects[k], fmt::format("{}.objects[{}]", where, k), map, t));
  }
  return t;
}

}  // namespace

FloorMap ParseFloorMap(const std::string& json_text, const std::string& source) {
  Json j;
  try {
    j = Json::parse(json_text);
  } catch (const Json::parse_error& e) {
    Fail("{}: not valid JSON ({})", source, e.what());
  }
  if (!j.is_object()) Fail("{}: a floor map must be a JSON object", source);
  FloorMap map;
  map.source = source;
  map.name = j.value("name", std::string("map"));
  if (j.contains("units") && j["units"] != "m") Fail("{}: 'units' must be \"m\"", source);
  const Json& walls = List(j, "walls", source);
  for (size_t i = 0; i < walls.size(); ++i) {
    const std::string where = fmt::format("{}: walls[{}]", source, i);
    if (!walls[i].is_object()) Fail("{}: must be an object", where);
    map.walls.push_back(
        {walls[i].value("name", fmt::format("wall{}", i)), ParsePolygon(walls[i], where)});
  }
  const Json& tables = List(j, "tables", source);
  for (size_t i = 0; i < tables.size(); ++i) {
    map.tables.push_back(ParseMapTable(tables[i], fmt::format("{}: tables[{}]", source, i), map));
  }
  const Json& regions = List(j, "regions", source);
  for (size_t i = 0; i < regions.size(); ++i) {
    const std::string where = fmt::format("{}: regions[{}]", source, i);
    if (!regions[i].is_object()) Fail("{}: must be an object", where);
    map.regions.push_back({Name(regions[i], where), ParsePolygon(regions[i], where)});
  }
  if (map.walls.empty() && map.tables.empty()) Fail("{}: no walls and no tables", source);
  return map;
}

FloorMap ReadFloorMap(const std::string& name_or_path) {
  // A bare name is a bundled map (datasets/maps/NAME.json).
  const std::string bundled =
      std::string(PBDVR_SOURCE_DIR) + "/datasets/maps/" + name_or_path + ".json";
  const bool is_name =
      name_or_path.find('/') == std::string::npos && name_or_path.find('.') == std::string::npos;
  const std::string path =
      is_name && !std::filesystem::exists(name_or_path) && std::filesystem::exists(bundled)
          ? bundled
          : name_or_path;
  return ParseFloorMap(ReadFile(path), path);
}

double DistanceToPolygon(const Polygon2& polygon, const Eigen::Vector2d& p) {
  return bg::distance(BPoint(p.x(), p.y()), ToBoost(polygon));
}

bool PolygonContains(const Polygon2& polygon, const Eigen::Vector2d& p) {
  return bg::covered_by(BPoint(p.x(), p.y()), ToBoost(polygon));
}

Eigen::Vector2d ClosestBoundaryPoint(const Polygon2& polygon, const Eigen::Vector2d& p, int* edge) {
  // Boost 1.74 has no closest-points query; the projection onto each edge is two lines.
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d closest = polygon.empty() ? p : polygon[0];
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d c = a + s * ab;
    if ((c - p).norm() < best) {
      best = (c - p).norm();
      closest = c;
      if (edge) *edge = static_cast<int>(i);
    }
  }
  return closest;
}

double SignedDistanceToPolygon(const Polygon2& polygon, const Eigen::Vector2d& p) {
  if (!PolygonContains(polygon, p)) return DistanceToPolygon(polygon, p);
  return -(ClosestBoundaryPoint(polygon, p) - p).norm();
}

Eigen::Vector2d Centroid(const Polygon2& polygon) {
  BPoint c(0.0, 0.0);  // set by bg::centroid; initialised so GCC sees no uninitialised read
  bg::centroid(ToBoost(polygon), c);
  return {c.x(), c.y()};
}

double Clearance(const FloorMap& map, const Eigen::Vector2d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& w : map.walls) d = std::min(d, DistanceToPolygon(w.polygon, p));
  for (const auto& t : map.tables) d = std::min(d, DistanceToPolygon(t.polygon, p));
  return d;
}

bool IsBasePositionFree(const FloorMap& map, const Eigen::Vector2d& p, double radius_m,
                        double margin_m) {
  return Clearance(map, p) > radius_m + margin_m;
}

}  // namespace pbdvr::robot
