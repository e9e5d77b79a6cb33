#pragma once
// Floor-plan maps for mobile manipulation (thesis 3.2, figure 3.6): walls and tables as 2D
// polygons in the world frame (metres, z up), tables with a height and the objects on them,
// and named regions. Format in datasets/README.md "Floor-plan maps"; bundled:
// datasets/maps/two_rooms.json. Geometry by Boost.Geometry (kept out of this header).

#include <string>
#include <vector>

#include <Eigen/Core>

namespace pbdvr::robot {

// A simple polygon (counter-clockwise or clockwise, not closed: the last vertex joins the first).
using Polygon2 = std::vector<Eigen::Vector2d>;

struct MapObject {
  std::string name;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // centre, world frame
  Eigen::Vector3d size_m = Eigen::Vector3d::Constant(0.05);
};

struct MapTable {
  std::string name;
  Polygon2 polygon;
  double height_m = 0.72;  // top surface above the floor
  std::vector<MapObject> objects;
};

struct MapWall {
  std::string name;
  Polygon2 polygon;
};

struct MapRegion {
  std::string name;
  Polygon2 polygon;
};

struct FloorMap {
  std::string name, source;
  std::vector<MapWall> walls;
  std::vector<MapTable> tables;
  std::vector<MapRegion> regions;

  // Lookups by name; nullptr when absent.
  const MapTable* FindTable(const std::string& name) const;
  const MapRegion* FindRegion(const std::string& name) const;
  // The object and the table it stands on.
  const MapObject* FindObject(const std::string& name, const MapTable** table = nullptr) const;
  // The table a region stands for: the first whose centroid lies in it. Throws pbdvr::Error
  // naming the map when the region is unknown (with the known ones) or holds no table.
  const MapTable& TableInRegion(const std::string& region_name) const;
  // Every object name, for "unknown object" errors.
  std::vector<std::string> ObjectNames() const;
  // Axis-aligned bounds of every polygon: min x, min y, max x, max y.
  Eigen::Vector4d Bounds() const;
};

// Reads a map file, or a bundled map by name ("two_rooms": datasets/maps/two_rooms.json);
// throws pbdvr::Error naming the file and the field ("walls[2].polygon[1]").
FloorMap ReadFloorMap(const std::string& name_or_path);
FloorMap ParseFloorMap(const std::string& json_text, const std::string& source);

// Euclidean distance from p to the polygon (0 on the boundary and inside).
double DistanceToPolygon(const Polygon2& polygon, const Eigen::Vector2d& p);
// Signed: positive outside, negative inside (minus the distance to the boundary).
double SignedDistanceToPolygon(const Polygon2& polygon, const Eigen::Vector2d& p);
bool PolygonContains(const Polygon2& polygon, const Eigen::Vector2d& p);
// Closest point of the polygon's boundary to p, and the index of the edge it lies on (edge i
// joins vertex i and i + 1).
Eigen::Vector2d ClosestBoundaryPoint(const Polygon2& polygon, const Eigen::Vector2d& p,
                                     int* edge = nullptr);
Eigen::Vector2d Centroid(const Polygon2& polygon);

// Clearance of a point: the smallest distance to any wall or table (0 when inside one).
double Clearance(const FloorMap& map, const Eigen::Vector2d& p);
// A base disk of `radius_m` at p, grown by `margin_m`, is clear of every wall and table.
bool IsBasePositionFree(const FloorMap& map, const Eigen::Vector2d& p, double radius_m,
                        double margin_m);

}  // namespace pbdvr::robot
