#pragma once
// A constructed demonstration scene for the task tests: table at z = 0.7, two 5 cm boxes, a peg
// and a container with a hole.

#include "pbdvr/core/json.h"
#include "pbdvr/session/session.h"
#include "pbdvr/task/recognition.h"

namespace pbdvr::task::testing {

inline Eigen::Isometry3d At(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

inline scene::Scene Blocks() {
  return scene::SceneFromJson(Json::parse(R"({"name": "blocks", "objects": [
    {"name": "table", "role": "table", "shape": "plane", "size": {"x": 1.2, "y": 0.8},
     "pose": {"t": [0, 0, 0.7], "q": [1, 0, 0, 0]}},
    {"name": "red", "role": "graspable", "shape": "box", "size": {"x": 0.05, "y": 0.05, "z": 0.05},
     "pose": {"t": [0.1, 0, 0.725], "q": [1, 0, 0, 0]}},
    {"name": "blue", "role": "graspable", "shape": "box", "size": {"x": 0.05, "y": 0.05, "z": 0.05},
     "pose": {"t": [-0.2, 0.1, 0.725], "q": [1, 0, 0, 0]}},
    {"name": "peg", "role": "graspable", "shape": "cylinder", "size": {"radius": 0.01, "height": 0.06},
     "pose": {"t": [0, -0.2, 0.73], "q": [1, 0, 0, 0]}},
    {"name": "box", "role": "container", "shape": "container",
     "size": {"x": 0.1, "y": 0.1, "z": 0.06, "hole_radius": 0.015, "hole_depth": 0.04},
     "pose": {"t": [0.3, 0.2, 0.73], "q": [1, 0, 0, 0]}}]})"),
                              "blocks");
}

// Events and poses built step by step: Grasp(t, object) then Release(t, object, pose).
struct DemoBuilder {
  DemonstrationEvents demo{Blocks(), {}, {}};
  DemoBuilder& Grasp(double t_s, const std::string& object) {
    const int64_t t = static_cast<int64_t>(t_s * 1e9);
    demo.events.push_back({t, "grasp", object, "{}"});
    return *this;
  }
  DemoBuilder& Release(double t_s, const std::string& object, const Eigen::Isometry3d& pose,
                       double hand_speed_m_s = 0.0) {
    const int64_t t = static_cast<int64_t>(t_s * 1e9);
    demo.poses.push_back({t, object, pose});
    demo.events.push_back(
        {t, "release", object, Json({{"hand_speed_m_s", hand_speed_m_s}}).dump()});
    return *this;
  }
};

}  // namespace pbdvr::task::testing
