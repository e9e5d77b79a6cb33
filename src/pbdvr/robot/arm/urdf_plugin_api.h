#pragma once
// The urdfdom plugin's interface (pbdvr/core/plugin.h): urdf::parseURDF in libpbdvr_urdf.so,
// so that only processes that read URDF files load urdfdom, TinyXML and console_bridge. It
// gives the parsed model as a plain tree of what arm/urdf.cc reads.

#include <array>
#include <string>
#include <vector>

namespace pbdvr::robot {

// A <collision> geometry.
struct UrdfGeometry {
  enum Kind { kSphere, kBox, kCylinder, kOther };  // kOther: a mesh (no size read)
  int kind = kOther;
  double radius_m = 0;                 // sphere, cylinder
  std::array<double, 3> box_size_m{};  // box
};

// An <origin>: translation and unit quaternion (w, x, y, z) as urdfdom read them.
struct UrdfPose {
  std::array<double, 3> xyz{};
  std::array<double, 4> wxyz{1, 0, 0, 0};
};

struct UrdfLinkNode {
  std::string name;
  // The geometries of its collision elements in file order (those with a geometry).
  std::vector<UrdfGeometry> collisions;
  int parent_link = -1;   // index in UrdfTree::links; -1 for the root
  int parent_joint = -1;  // index in UrdfTree::joints; -1 for the root
  int child_links = 0;    // how many links hang below it
};

struct UrdfJointNode {
  enum Type { kUnknown, kRevolute, kContinuous, kPrismatic, kFloating, kPlanar, kFixed };
  std::string name;
  int type = kUnknown;
  std::string parent_link, child_link;
  UrdfPose parent_from_joint;  // <origin>
  std::array<double, 3> axis{};
  bool has_limits = false;  // a <limit> element
  double lower = 0, upper = 0, velocity = 0;
};

struct UrdfTree {
  bool ok = false;
  std::string error;  // !ok: urdfdom's first error message (may span lines), or empty
  std::string name;   // <robot name>
  int root_link = -1;
  std::vector<UrdfLinkNode> links;  // by name, as urdfdom keeps them
  std::vector<UrdfJointNode> joints;
};

struct UrdfApi {
  static constexpr const char* kName = "urdf";
  static constexpr int kAbi = 1;
  // Parses URDF XML text; console_bridge's messages are captured, not printed (thread-safe).
  UrdfTree (*parse)(const std::string& xml) = nullptr;
};

}  // namespace pbdvr::robot
