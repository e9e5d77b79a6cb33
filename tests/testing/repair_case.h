#pragma once
// The collision-repair case shared by the robot tests and the simulate benchmark (header-only;
// needs pbdvr_robot): a table at z = 0, an 8 x 8 x 16 cm box at (0.5, 0, 0.08) in front of a
// Puma at the origin, and a learned-looking path across the workspace at 10 cm height through
// the box.

#include "pbdvr/nurbs/fit.h"
#include "pbdvr/traj/trajectory_export.h"
#include "testing/scenes.h"

namespace pbdvr::testing {

inline scene::Scene BoxScene(const Eigen::Vector3d& box_centre = {0.5, 0.0, 0.08}) {
  return MakeScene("repair", {Table(0.0, 2.0, 2.0), Box("obstacle", {0.08, 0.08, 0.16}, box_centre,
                                                        scene::Role::kObstacle)});
}

inline nurbs::Curve PathThroughBox(const Eigen::Vector3d& start = {0.5, -0.25, 0.1}) {
  nurbs::InterpolationOptions o;
  return nurbs::Interpolate(
      o, {start, {0.52, -0.12, 0.11}, {0.5, 0.0, 0.1}, {0.48, 0.12, 0.11}, {0.5, 0.25, 0.1}});
}

// 0.1 m/s, 0.5 m/s^2, a waypoint every 50 ms.
inline traj::TrajectoryExportOptions RepairTiming() {
  traj::TrajectoryExportOptions t;
  t.speed_m_s = 0.1;
  t.max_accel_m_s2 = 0.5;
  t.sample_period_s = 0.05;
  return t;
}

}  // namespace pbdvr::testing
