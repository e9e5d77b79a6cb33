#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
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

}  // namespace
}  // namespace pbdvr::scene
