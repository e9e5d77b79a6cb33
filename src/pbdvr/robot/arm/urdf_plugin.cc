// libpbdvr_urdf.so (pbdvr/robot/arm/urdf_plugin_api.h): urdfdom's parser for arm/urdf.cc, its
// model copied into a plain tree.

#include <exception>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "pbdvr/core/plugin.h"
#include "pbdvr/robot/arm/urdf_plugin_api.h"

namespace pbdvr::robot {
namespace {

// urdfdom reports parse errors through console_bridge (to stderr, several lines); capture them
// so that the user sees one line, urdf.cc's, naming the file.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) {
      first_error = text;
    }
  }
  std::string first_error;
};

std::mutex& ParserMutex() {
  static std::mutex m;
  return m;
}

UrdfGeometry ToGeometry(const urdf::Geometry& g) {
  UrdfGeometry out;
  if (g.type == urdf::Geometry::CYLINDER) {
    out.kind = UrdfGeometry::kCylinder;
    out.radius_m = static_cast<const urdf::Cylinder&>(g).radius;
  } else if (g.type == urdf::Geometry::SPHERE) {
    out.kind = UrdfGeometry::kSphere;
    out.radius_m = static_cast<const urdf::Sphere&>(g).radius;
  } else if (g.type == urdf::Geometry::BOX) {
    const urdf::Vector3& d = static_cast<const urdf::Box&>(g).dim;
    out.kind = UrdfGeometry::kBox;
    out.box_size_m = {d.x, d.y, d.z};
  }
  return out;
}

int ToJointType(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return UrdfJointNode::kRevolute;
    case urdf::Joint::CONTINUOUS:
      return UrdfJointNode::kContinuous;
    case urdf::Joint::PRISMATIC:
      return UrdfJointNode::kPrismatic;
    case urdf::Joint::FLOATING:
      return UrdfJointNode::kFloating;
    case urdf::Joint::PLANAR:
      return UrdfJointNode::kPlanar;
    case urdf::Joint::FIXED:
      return UrdfJointNode::kFixed;
  }
  return UrdfJointNode::kUnknown;
}

UrdfJointNode ToJoint(const urdf::Joint& j) {
  UrdfJointNode out;
  out.name = j.name;
  out.type = ToJointType(j.type);
  out.parent_link = j.parent_link_name;
  out.child_link = j.child_link_name;
  const urdf::Pose& p = j.parent_to_joint_origin_transform;
  out.parent_from_joint.xyz = {p.position.x, p.position.y, p.position.z};
  out.parent_from_joint.wxyz = {p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z};
  out.axis = {j.axis.x, j.axis.y, j.axis.z};
  if (j.limits) {
    out.has_limits = true;
    out.lower = j.limits->lower;
    out.upper = j.limits->upper;
    out.velocity = j.limits->velocity;
  }
  return out;
}

UrdfTree ToTree(const urdf::ModelInterface& model) {
  UrdfTree tree;
  tree.ok = true;
  tree.name = model.getName();
  std::map<const urdf::Joint*, int> joint_index;
  for (const auto& [name, joint] : model.joints_) {
    if (!joint) continue;
    joint_index[joint.get()] = static_cast<int>(tree.joints.size());
    tree.joints.push_back(ToJoint(*joint));
  }
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  std::map<const urdf::Link*, int> link_index;
  for (const auto& l : links) link_index[l.get()] = static_cast<int>(link_index.size());
  for (const auto& l : links) {
    UrdfLinkNode node;
    node.name = l->name;
    std::vector<urdf::CollisionSharedPtr> all = l->collision_array;
    if (all.empty() && l->collision) all.push_back(l->collision);
    for (const auto& c : all) {
      if (c && c->geometry) node.collisions.push_back(ToGeometry(*c->geometry));
    }
    if (const urdf::LinkSharedPtr parent = l->getParent()) {
      const auto it = link_index.find(parent.get());
      if (it != link_index.end()) node.parent_link = it->second;
    }
    if (l->parent_joint) {
      const auto it = joint_index.find(l->parent_joint.get());
      if (it != joint_index.end()) node.parent_joint = it->second;
    }
    node.child_links = static_cast<int>(l->child_links.size());
    tree.links.push_back(std::move(node));
  }
  if (const urdf::LinkConstSharedPtr root = model.getRoot()) {
    const auto it = link_index.find(root.get());
    if (it != link_index.end()) tree.root_link = it->second;
  }
  return tree;
}

UrdfTree Parse(const std::string& xml) {
  std::lock_guard<std::mutex> lock(ParserMutex());
  CaptureHandler capture;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    capture.first_error = e.what();
    model.reset();
  }
  console_bridge::useOutputHandler(previous);
  UrdfTree tree;
  if (model) {
    tree = ToTree(*model);
  } else {
    tree.error = capture.first_error;
  }
  return tree;
}

const UrdfApi kUrdfApi{&Parse};

}  // namespace
}  // namespace pbdvr::robot

PBDVR_PLUGIN_ENTRY(urdf, pbdvr::robot::UrdfApi, pbdvr::robot::kUrdfApi)
