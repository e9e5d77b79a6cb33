// Floor-plan maps: distances to polygons against hand-computed cases and a brute-force
// reference, base-pose validity, the bundled map and malformed map files.

#include "pbdvr/robot/mobile/floor_map.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"

namespace pbdvr::robot {
namespace {

const Polygon2 kSquare = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

// Independent reference: the smallest distance to densely sampled boundary points.
double BruteForceBoundaryDistance(const Polygon2& polygon, const Eigen::Vector2d& p) {
  double best = 1e300;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d a = polygon[i], b = polygon[(i + 1) % polygon.size()];
    for (int k = 0; k <= 20000; ++k)
      best = std::min(best, (a + (b - a) * (k / 20000.0) - p).norm());
  }
  return best;
}

TEST(FloorMap, DistanceToSquareHandComputed) {
  EXPECT_NEAR(DistanceToPolygon(kSquare, {2.0, 0.5}), 1.0, 1e-12);
  EXPECT_NEAR(DistanceToPolygon(kSquare, {2.0, 2.0}), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(DistanceToPolygon(kSquare, {-0.3, -0.4}), 0.5, 1e-12);
  EXPECT_EQ(DistanceToPolygon(kSquare, {0.5, 0.5}), 0.0);
  EXPECT_EQ(DistanceToPolygon(kSquare, {1.0, 0.5}), 0.0);  // on the boundary
  EXPECT_NEAR(SignedDistanceToPolygon(kSquare, {0.5, 0.25}), -0.25, 1e-12);
  EXPECT_NEAR(SignedDistanceToPolygon(kSquare, {1.5, 0.5}), 0.5, 1e-12);
  // Clockwise order gives the same answers.
  const Polygon2 cw = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  EXPECT_NEAR(DistanceToPolygon(cw, {2.0, 2.0}), std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(PolygonContains(cw, {0.2, 0.9}));
}

TEST(FloorMap, DistanceToTriangleAndClosestEdge) {
  const Polygon2 tri = {{0, 0}, {4, 0}, {0, 3}};
  // The hypotenuse 3x + 4y = 12: distance from (4, 3) is |12 + 12 - 12| / 5.
  EXPECT_NEAR(DistanceToPolygon(tri, {4, 3}), 12.0 / 5.0, 1e-12);
  int edge = -1;
  const Eigen::Vector2d c = ClosestBoundaryPoint(tri, {2, -1}, &edge);
  EXPECT_EQ(edge, 0);
  EXPECT_NEAR((c - Eigen::Vector2d(2, 0)).norm(), 0.0, 1e-12);
  ClosestBoundaryPoint(tri, {4, 3}, &edge);
  EXPECT_EQ(edge, 1);
  EXPECT_NEAR((Centroid(tri) - Eigen::Vector2d(4.0 / 3, 1.0)).norm(), 0.0, 1e-12);
}

TEST(FloorMap, DistanceMatchesBruteForce) {
  const Polygon2 l_shape = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};
  Rng rng(5);
  for (int i = 0; i < 200; ++i) {
    const double y = rng.Uniform(-2, 5);  // y first: GCC's order of the old call arguments
    const Eigen::Vector2d p(rng.Uniform(-2, 5), y);
    const double ref = BruteForceBoundaryDistance(l_shape, p);
    const double signed_d = SignedDistanceToPolygon(l_shape, p);
    EXPECT_NEAR(std::abs(signed_d), ref, 1e-3) << p.transpose();
    EXPECT_NEAR(DistanceToPolygon(l_shape, p), signed_d > 0 ? ref : 0.0, 1e-3);
  }
}

TEST(FloorMap, BundledTwoRooms) {
  const FloorMap map =
      ReadFloorMap(std::string(PBDVR_SOURCE_DIR) + "/datasets/maps/two_rooms.json");
  EXPECT_EQ(map.walls.size(), 6u);
  EXPECT_EQ(map.tables.size(), 4u);
  const MapTable* table = nullptr;
  const MapObject* cube = map.FindObject("blue_cube", &table);
  ASSERT_NE(cube, nullptr);
  EXPECT_EQ(table->name, "table_b1");
  EXPECT_NEAR(cube->position_m.z(), 0.72 + 0.025, 1e-12);  // stands on the table top
  EXPECT_EQ(map.FindObject("green_ball"), nullptr);
  ASSERT_NE(map.FindRegion("door"), nullptr);
  // The door's centre is free for the Nomad (0.5 m to either jamb), a point 0.2 m from the
  // dividing wall is not; the clearance there is 0.2 m exactly.
  EXPECT_TRUE(IsBasePositionFree(map, {5.0, 2.0}, 0.25, 0.05));
  EXPECT_NEAR(Clearance(map, {5.0, 2.0}), 0.5, 1e-12);
  EXPECT_FALSE(IsBasePositionFree(map, {4.75, 1.0}, 0.25, 0.05));
  EXPECT_NEAR(Clearance(map, {4.75, 1.0}), 0.2, 1e-12);
  EXPECT_FALSE(IsBasePositionFree(map, {8.5, 3.0}, 0.25, 0.05));  // on a table
  const Eigen::Vector4d b = map.Bounds();
  EXPECT_NEAR(b[0], -0.1, 1e-12);
  EXPECT_NEAR(b[3], 4.1, 1e-12);
}

TEST(FloorMap, TableInRegionIsTheFirstTableWhoseCentreItHolds) {
  const FloorMap map =
      ReadFloorMap(std::string(PBDVR_SOURCE_DIR) + "/datasets/maps/two_rooms.json");
  // The bundled regions and tables are axis-aligned rectangles: the reference is a bounds check
  // on the mean of the four corners, in the map's table order.
  for (const char* name : {"room_a", "room_b", "release_zone"}) {
    const MapRegion& r = *map.FindRegion(name);
    std::string expected;
    for (const auto& t : map.tables) {
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (const auto& v : t.polygon) c += v / static_cast<double>(t.polygon.size());
      double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
      for (const auto& v : r.polygon) {
        x0 = std::min(x0, v.x()), y0 = std::min(y0, v.y());
        x1 = std::max(x1, v.x()), y1 = std::max(y1, v.y());
      }
      if (c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1) {
        expected = t.name;
        break;
      }
    }
    ASSERT_FALSE(expected.empty()) << name;
    EXPECT_EQ(map.TableInRegion(name).name, expected) << name;
  }
  EXPECT_EQ(map.TableInRegion("room_b").name, "table_b1");
  try {
    map.TableInRegion("door");
    ADD_FAILURE() << "the door holds no table";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'door' holds no table"), std::string::npos) << e.what();
  }
  try {
    map.TableInRegion("attic");
    ADD_FAILURE() << "no region attic";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("regions: room_a, room_b, door, release_zone"),
              std::string::npos)
        << e.what();
  }
}

void ExpectBadMap(const std::string& text, const std::string& fragment) {
  try {
    ParseFloorMap(text, "m.json");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

TEST(FloorMap, MalformedMapsAreErrorsNamingTheField) {
  const std::string wall = R"({"name": "w", "polygon": [[0,0],[1,0],[1,1],[0,1]]})";
  ExpectBadMap("not json", "not valid JSON");
  ExpectBadMap("[]", "must be a JSON object");
  ExpectBadMap("{}", "no walls and no tables");
  ExpectBadMap(R"({"walls": [{"polygon": [[0,0],[1,0]]}]})", "walls[0].polygon: needs at least 3");
  ExpectBadMap(R"({"walls": [{"polygon": [[0,0],[1,"a"],[1,1]]}]})", "walls[0].polygon[1][1]");
  ExpectBadMap(R"({"walls": [{"polygon": [[0,0],[1,1],[1,0],[0,1]]}]})", "not a simple polygon");
  ExpectBadMap(R"({"units": "cm", "walls": [)" + wall + "]}", "'units'");
  ExpectBadMap(R"({"walls": [)" + wall +
                   R"(], "tables": [{"name": "t", "height_m": 0.7, "polygon": [[0,0],[1,0],[1,1]],
                 "objects": [{"name": "cube", "position": [0.2, 0.8]}]}]})",
               "tables[0].objects[0].position: (0.2, 0.8) is not on table 't'");
  ExpectBadMap(R"({"tables": [{"name": "t", "polygon": [[0,0],[1,0],[1,1]]}]})",
               "tables[0].height_m: missing");
  ExpectBadMap(R"({"tables": [{"name": "t", "height_m": 0.7, "polygon": [[0,0],[1,0],[1,1]],
                 "objects": [{"name": "c", "position": [0.5, 0.2]}, {"name": "c", "position": [0.6, 0.2]}]}]})",
               "object 'c' defined twice");
}

}  // namespace
}  // namespace pbdvr::robot
