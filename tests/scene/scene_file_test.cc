#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/scene/geometry.h"
#include "pbdvr/scene/scene.h"
#include "testing/scenes.h"

namespace pbdvr::scene {
namespace {

Json Minimal() {
  return Json::parse(R"({"name": "t", "objects": [
    {"name": "table", "role": "table", "shape": "plane", "size": {"x": 1, "y": 1},
     "pose": {"t": [0, 0, 0.7], "q": [1, 0, 0, 0]}},
    {"name": "peg", "role": "graspable", "shape": "cylinder", "size": {"radius": 0.01, "height": 0.08},
     "colour": "green", "pose": {"t": [0.1, 0, 0.74], "q": [1, 0, 0, 0]}},
    {"name": "c", "role": "container", "shape": "container",
     "size": {"x": 0.1, "y": 0.1, "z": 0.06, "hole_radius": 0.015, "hole_depth": 0.04},
     "pose": {"t": [0.3, 0, 0.73], "q": [1, 0, 0, 0]}}]})");
}

std::string ErrorOf(const Json& j) {
  try {
    SceneFromJson(j, "s.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SceneFile, ParsesAndRoundTrips) {
  const Scene s = SceneFromJson(Minimal(), "s.json");
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_DOUBLE_EQ(s.table_z_m(), 0.7);
  const SceneObject& peg = s.Require("peg", "test");
  EXPECT_EQ(peg.shape, Shape::kCylinder);
  EXPECT_DOUBLE_EQ(peg.HalfHeight(), 0.04);
  EXPECT_EQ(peg.colour, "green");
  EXPECT_DOUBLE_EQ(s.Require("c", "test").hole_radius_m, 0.015);
  const Scene back = SceneFromJson(SceneToJson(s), "back");
  EXPECT_EQ(SceneToJson(back), SceneToJson(s));
  const Scene from_session = SceneFromSessionObjects(ToSessionObjects(s), "session");
  EXPECT_EQ(SceneToJson(from_session)["objects"], SceneToJson(s)["objects"]);
}

TEST(SceneFile, BadScenesNameTheProblem) {
  Json j = Minimal();
  j["objects"].erase(0);
  EXPECT_NE(ErrorOf(j).find("no table"), std::string::npos);
  j = Minimal();
  j["objects"][1]["name"] = "table";
  EXPECT_NE(ErrorOf(j).find("used twice"), std::string::npos);
  j = Minimal();
  j["objects"][1]["size"]["radius"] = -1;
  EXPECT_NE(ErrorOf(j).find("'peg'"), std::string::npos);
  j = Minimal();
  j["objects"][1]["shape"] = "torus";
  EXPECT_NE(ErrorOf(j).find("unknown shape"), std::string::npos);
  j = Minimal();
  j["objects"][2]["size"]["hole_radius"] = 0.06;
  EXPECT_NE(ErrorOf(j).find("does not fit"), std::string::npos);
  j = Minimal();
  j["objects"][1]["pose"]["q"] = {2, 0, 0, 0};
  EXPECT_NE(ErrorOf(j).find("quaternion"), std::string::npos);
  j = Minimal();
  j["objects"][1]["size"].erase("height");
  EXPECT_NE(ErrorOf(j).find("height"), std::string::npos);
  EXPECT_NE(ErrorOf(Json::array()).find("JSON object"), std::string::npos);
}

TEST(SceneFile, RequireListsTheObjects) {
  const Scene s = testing::TwoBoxes();
  try {
    s.Require("green", "events row 3");
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("events row 3"), std::string::npos);
    EXPECT_NE(m.find("'green'"), std::string::npos);
    EXPECT_NE(m.find("red, blue"), std::string::npos);
  }
}

TEST(SceneFile, YawAndTilt) {
  EXPECT_NEAR(Yaw(testing::At(0, 0, 0, 0.4)), 0.4, 1e-12);
  EXPECT_NEAR(Tilt(testing::At(0, 0, 0, 2.0)), 0.0, 1e-7);
  Eigen::Isometry3d p(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(Tilt(p), 0.3, 1e-12);
}

TEST(MakeObject, SetsTheFieldsGiven) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.1, -0.2, 0.75);
  pose.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const SceneObject c = MakeObject("cup", Role::kContainer, Shape::kContainer,
                                   Eigen::Vector3d(0.1, 0.12, 0.06), pose, "#112233");
  EXPECT_EQ(c.name, "cup");
  EXPECT_EQ(c.role, Role::kContainer);
  EXPECT_EQ(c.shape, Shape::kContainer);
  EXPECT_EQ(c.size_m, Eigen::Vector3d(0.1, 0.12, 0.06));
  EXPECT_EQ(c.colour, "#112233");
  EXPECT_EQ(c.world_from_object.matrix(), pose.matrix());
  EXPECT_EQ(c.hole_radius_m, 0.0);  // the hole is the caller's to set
  EXPECT_EQ(c.hole_depth_m, 0.0);
}

// An upright box: centred where asked, its faces half its extents away along the world axes. A
// ball centred outside each face reaches 1 cm into the box (penetration depth is exact to
// rounding for a sphere whose centre lies outside the other part, geometry.h).
TEST(MakeObject, UprightBoxSpansItsExtentsAboutItsCentre) {
  const Eigen::Vector3d centre(0.4, 0.1, 0.8), size(0.2, 0.1, 0.06);
  const SceneObject b = MakeObject("b", Role::kObstacle, Shape::kBox, size, centre, "red");
  EXPECT_EQ(b.world_from_object.translation(), centre);
  EXPECT_EQ(b.world_from_object.linear(), Eigen::Matrix3d::Identity());
  EXPECT_DOUBLE_EQ(b.HalfHeight(), 0.03);
  EXPECT_EQ(b.HalfFootprint(), Eigen::Vector2d(0.1, 0.05));
  const std::vector<ConvexPart> parts = ConvexParts(b);
  ASSERT_EQ(parts.size(), 1u);
  const Eigen::Isometry3d world_from_part = b.world_from_object * parts[0].object_from_part;
  const ConvexPart ball = MakeSphere(0.03, Eigen::Isometry3d::Identity());
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
      at.translation() = centre + sign * (0.5 * size[axis] + 0.02) * Eigen::Vector3d::Unit(axis);
      EXPECT_NEAR(Distance(parts[0], world_from_part, ball, at).distance_m, -0.01, 1e-9)
          << "axis " << axis << " sign " << sign;
    }
  }
}

}  // namespace
}  // namespace pbdvr::scene
