#pragma once
// A serial arm from a URDF file, read with Debian's urdfdom (in the plugin libpbdvr_urdf.so,
// arm/urdf_plugin_api.h, loaded on the first URDF): the chain of joints from the root link to
// the tip link (the only leaf, or UrdfOptions::tip). Each revolute, continuous or
// prismatic joint becomes a model.h Joint with its <origin> as parent_from_origin and its
// <axis>; fixed joints are folded into their neighbours (before the first moving joint into
// base_from_link0, after the last into its origin_from_child). Limits and velocities come from
// <limit>; the capsule radius of a link from its <collision> geometry (cylinder or sphere
// radius, half the middle dimension of a box; the largest over several collision elements),
// UrdfOptions::default_link_radius_m when it has none (or only a mesh). Format notes in
// datasets/README.md "Robot models: URDF, grippers, compositions".

#include <string>
#include <string_view>

#include "pbdvr/robot/arm/model.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::robot {

struct UrdfOptions {
  std::string tip;                      // tip link name; empty: the only leaf link
  double default_link_radius_m = 0.04;  // capsule radius of a link without collision geometry
  double default_max_velocity = 1.0;    // rad/s or m/s when <limit velocity> is missing or 0
  std::string Check() const;
  void Describe(OptionRegistry& r, std::string_view section);
};

// Throws pbdvr::Error, one line naming the file: unreadable or malformed XML, no moving joint
// between root and tip, several leaves and no tip given, unknown tip, floating/planar joints,
// bad limits.
RobotModel LoadUrdfRobot(const std::string& path, const UrdfOptions& options = {});
// The same from XML text; `source` names it in errors.
RobotModel ParseUrdfRobot(const std::string& xml, const std::string& source,
                          const UrdfOptions& options = {});

}  // namespace pbdvr::robot
