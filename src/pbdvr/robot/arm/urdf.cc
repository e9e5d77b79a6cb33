#include "pbdvr/robot/arm/urdf.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/core/plugin.h"
#include "pbdvr/robot/arm/urdf_plugin_api.h"

namespace pbdvr::robot {
namespace {

Eigen::Isometry3d ToEigen(const UrdfPose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.xyz[0], p.xyz[1], p.xyz[2]);
  Eigen::Quaterniond q(p.wxyz[0], p.wxyz[1], p.wxyz[2], p.wxyz[3]);
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

std::string OneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && (s.back() == ' ' || s.back() == '.')) s.pop_back();
  return s;
}

double CollisionRadius(const UrdfLinkNode& link, double fallback) {
  double r = -1;
  for (const UrdfGeometry& g : link.collisions) {
    if (g.kind == UrdfGeometry::kCylinder || g.kind == UrdfGeometry::kSphere) {
      r = std::max(r, g.radius_m);
    } else if (g.kind == UrdfGeometry::kBox) {
      double dims[3] = {g.box_size_m[0], g.box_size_m[1], g.box_size_m[2]};
      std::sort(dims, dims + 3);
      r = std::max(r, 0.5 * dims[1]);
    }
  }
  return r >= 0 ? r : fallback;
}

// The URDF tree of `xml` (urdfdom, in libpbdvr_urdf.so); its first error (one line, naming
// `source`) otherwise.
UrdfTree ParseUrdfXml(const std::string& xml, const std::string& source) {
  UrdfTree urdf = Plugin<UrdfApi>().parse(xml);
  if (!urdf.ok) {
    Fail("{}: not a valid URDF{}", source, urdf.error.empty() ? "" : ": " + OneLine(urdf.error));
  }
  return urdf;
}

// The index of the link named `name`, or -1.
int FindLink(const UrdfTree& urdf, const std::string& name) {
  for (size_t i = 0; i < urdf.links.size(); ++i) {
    if (urdf.links[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// The link named `tip_name`, or the only leaf link when the name is empty.
int FindTip(const UrdfTree& urdf, int root, const std::string& tip_name,
            const std::string& source) {
  int tip = -1;
  if (!tip_name.empty()) {
    tip = FindLink(urdf, tip_name);
    if (tip < 0) Fail("{}: unknown tip link '{}'", source, tip_name);
    return tip;
  }
  std::vector<std::string> leaves;
  for (size_t i = 0; i < urdf.links.size(); ++i) {
    if (urdf.links[i].child_links == 0 && static_cast<int>(i) != root) {
      leaves.push_back(urdf.links[i].name);
      tip = static_cast<int>(i);
    }
  }
  if (leaves.empty()) {
    Fail("{}: URDF has no chain (the root link '{}' has no child)", source,
         urdf.links[static_cast<size_t>(root)].name);
  }
  if (leaves.size() > 1) {
    std::sort(leaves.begin(), leaves.end());
    std::string names;
    for (const auto& n : leaves) names += (names.empty() ? "" : ", ") + n;
    Fail("{}: URDF is a tree with {} leaf links ({}): choose the tip", source, leaves.size(),
         names);
  }
  return tip;
}

// The joints from root to tip (walked tip -> root, then reversed).
std::vector<const UrdfJointNode*> ChainToTip(const UrdfTree& urdf, int root, int tip,
                                             const std::string& source) {
  std::vector<const UrdfJointNode*> chain;
  for (int l = tip; l >= 0 && l != root;) {
    const UrdfLinkNode& link = urdf.links[static_cast<size_t>(l)];
    if (link.parent_joint < 0) Fail("{}: link '{}' has no parent joint", source, link.name);
    chain.push_back(&urdf.joints[static_cast<size_t>(link.parent_joint)]);
    l = link.parent_link;
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

// A moving URDF joint's axis, limits, speed limit and child link radius (the caller sets its
// parent_from_origin).
Joint MovingJoint(const UrdfTree& urdf, const UrdfJointNode& uj, const UrdfOptions& options,
                  const std::string& where) {
  if (uj.type != UrdfJointNode::kRevolute && uj.type != UrdfJointNode::kContinuous &&
      uj.type != UrdfJointNode::kPrismatic) {
    Fail("{}: only revolute, continuous, prismatic and fixed joints form a serial arm", where);
  }
  Joint j;
  j.name = uj.name;
  j.prismatic = uj.type == UrdfJointNode::kPrismatic;
  j.axis = Eigen::Vector3d(uj.axis[0], uj.axis[1], uj.axis[2]);
  if (!j.axis.allFinite() || j.axis.norm() < 1e-9)
    Fail("{}: axis must be a non-zero vector", where);
  j.axis.normalize();
  if (uj.type == UrdfJointNode::kContinuous) {
    j.lower = -M_PI;  // one turn either way: enough for IK, and Home() stays at 0
    j.upper = M_PI;
  } else {
    if (!uj.has_limits) Fail("{}: missing <limit>", where);
    j.lower = uj.lower;
    j.upper = uj.upper;
    if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || !(j.lower < j.upper)) {
      Fail("{}: <limit> lower must be below upper", where);
    }
  }
  j.max_velocity = options.default_max_velocity;
  if (uj.has_limits && uj.velocity > 0 && std::isfinite(uj.velocity)) {
    j.max_velocity = uj.velocity;
  }
  const int child = FindLink(urdf, uj.child_link);
  j.link_radius_m = child >= 0 ? CollisionRadius(urdf.links[static_cast<size_t>(child)],
                                                 options.default_link_radius_m)
                               : options.default_link_radius_m;
  return j;
}

}  // namespace

std::string UrdfOptions::Check() const {
  if (!(default_link_radius_m >= 0)) return "urdf default_link_radius_m must not be negative";
  if (!(default_max_velocity > 0)) return "urdf default_max_velocity must be positive";
  return {};
}

void UrdfOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "tip", &tip, "tip link of the chain (default: the only leaf link)");
  r.Add(s, "default_link_radius_m", &default_link_radius_m,
        "capsule radius of links without collision geometry, m");
  r.Add(s, "default_max_velocity", &default_max_velocity,
        "joint speed limit when <limit velocity> is missing, rad/s or m/s");
}

RobotModel ParseUrdfRobot(const std::string& xml, const std::string& source,
                          const UrdfOptions& options) {
  if (const std::string e = options.Check(); !e.empty()) Fail("{}: {}", source, e);
  const UrdfTree urdf = ParseUrdfXml(xml, source);
  const int root = urdf.root_link;
  if (root < 0) Fail("{}: URDF has no root link", source);
  const int tip = FindTip(urdf, root, options.tip, source);
  const std::vector<const UrdfJointNode*> chain = ChainToTip(urdf, root, tip, source);

  RobotModel m;
  m.name = urdf.name.empty() ? std::filesystem::path(source).stem().string() : urdf.name;
  m.source = source;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();  // fixed joints not yet folded
  for (const UrdfJointNode* uj : chain) {
    const std::string where = fmt::format("{}: joint '{}'", source, uj->name);
    const Eigen::Isometry3d origin = ToEigen(uj->parent_from_joint);
    if (uj->type == UrdfJointNode::kFixed) {
      pending = pending * origin;
      continue;
    }
    Joint j = MovingJoint(urdf, *uj, options, where);
    if (m.joints.empty()) {
      m.base_from_link0 = pending;
      j.parent_from_origin = origin;
    } else {
      j.parent_from_origin = pending * origin;
    }
    pending = Eigen::Isometry3d::Identity();
    m.joints.push_back(j);
  }
  if (m.joints.empty()) {
    Fail("{}: no moving joint between root link '{}' and tip link '{}'", source,
         urdf.links[static_cast<size_t>(root)].name, urdf.links[static_cast<size_t>(tip)].name);
  }
  m.joints.back().origin_from_child = pending;
  return m;
}

RobotModel LoadUrdfRobot(const std::string& path, const UrdfOptions& options) {
  std::ifstream in(path);
  if (!in) Fail("{}: cannot read the URDF file", path);
  std::stringstream text;
  text << in.rdbuf();
  return ParseUrdfRobot(text.str(), path, options);
}

}  // namespace pbdvr::robot
