#pragma once
// Demonstrations built step by step in the scene of the task tests (testing::Blocks: table at
// z = 0.7, two 5 cm boxes, a peg and a container with a hole).

#include "pbdvr/core/json.h"
#include "pbdvr/session/session.h"
#include "pbdvr/task/recognition.h"
#include "testing/scenes.h"

namespace pbdvr::task::testing {

using pbdvr::testing::At;
using pbdvr::testing::Blocks;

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
