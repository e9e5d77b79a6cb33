#pragma once
// Internal to the viewer module: robot link capsules as document nodes.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/robot/arm/model.h"

namespace pbdvr::viewer {

class DocumentBuilder;

// One capsule of the robot (robot/arm/capsules.h) and its node poses (7 floats per sample,
// world_from_node, SegmentNodePose of the capsule's ends).
struct RobotLinkTrack {
  std::string part;
  double radius_m = 0.0;
  double length_m = 0.0;
  std::vector<double> poses;
};

std::vector<RobotLinkTrack> RobotLinkTracks(const robot::RobotModel& model,
                                            const std::vector<Eigen::Isometry3d>& world_from_base,
                                            const std::vector<Eigen::VectorXd>& q);

struct FailedWaypoint {
  size_t index = 0;
  double t_s = 0.0;
  std::string problem;
};

// The robot's links in layer "robot" (ids prefix/<part>), decimated for display, its tool path,
// and the failing waypoints as red markers and events; links named by a collision are
// highlighted red over that waypoint.
void AddRobotNodes(DocumentBuilder& b, const robot::RobotModel& model, const std::string& prefix,
                   const std::vector<double>& t_s,
                   const std::vector<Eigen::Isometry3d>& world_from_base,
                   const std::vector<Eigen::VectorXd>& q,
                   const std::vector<FailedWaypoint>& failed);

}  // namespace pbdvr::viewer
