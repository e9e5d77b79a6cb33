#include "pbdvr/robot/arm/urdf.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::robot {
namespace {

// urdfdom reports parse errors through console_bridge (to stderr, several lines); capture them
// so that the user sees one line, ours, naming the file.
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

Eigen::Isometry3d ToEigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

std::string OneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && (s.back() == ' ' || s.back() == '.')) s.pop_back();
  return s;
}

double CollisionRadius(const urdf::Link& link, double fallback) {
  double r = -1;
  std::vector<urdf::CollisionSharedPtr> all = link.collision_array;
  if (all.empty() && link.collision) all.push_back(link.collision);
  for (const auto& c : all) {
    if (!c || !c->geometry) continue;
    const urdf::Geometry& g = *c->geometry;
    if (g.type == urdf::Geometry::CYLINDER) {
      r = std::max(r, static_cast<const urdf::Cylinder&>(g).radius);
    } else if (g.type == urdf::Geometry::SPHERE) {
      r = std::max(r, static_cast<const urdf::Sphere&>(g).radius);
    } else if (g.type == urdf::Geometry::BOX) {
      const urdf::Vector3& d = static_cast<const urdf::Box&>(g).dim;
      double dims[3] = {d.x, d.y, d.z};
      std::sort(dims, dims + 3);
      r = std::max(r, 0.5 * dims[1]);
    }
  }
  return r >= 0 ? r : fallback;
}

// The URDF model of `xml`; urdfdom's first error (one line, naming `source`) otherwise.
urdf::ModelInterfaceSharedPtr ParseUrdfXml(const std::string& xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr urdf;
  std::string parse_error;
  {
    std::lock_guard<std::mutex> lock(ParserMutex());
    CaptureHandler capture;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&capture);
    try {
      urdf = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      capture.first_error = e.what();
      urdf.reset();
    }
    console_bridge::useOutputHandler(previous);
    parse_error = capture.first_error;
  }
  if (!urdf) {
    Fail("{}: not a valid URDF{}", source, parse_error.empty() ? "" : ": " + OneLine(parse_error));
  }
  return urdf;
}

// The link named `tip_name`, or the only leaf link when the name is empty.
urdf::LinkConstSharedPtr FindTip(const urdf::ModelInterface& urdf,
                                 const urdf::LinkConstSharedPtr& root, const std::string& tip_name,
                                 const std::string& source) {
  urdf::LinkConstSharedPtr tip;
  if (!tip_name.empty()) {
    tip = urdf.getLink(tip_name);
    if (!tip) Fail("{}: unknown tip link '{}'", source, tip_name);
    return tip;
  }
  std::vector<urdf::LinkSharedPtr> links;
  urdf.getLinks(links);
  std::vector<std::string> leaves;
  for (const auto& l : links) {
    if (l->child_links.empty() && l != root) {
      leaves.push_back(l->name);
      tip = l;
    }
  }
  if (leaves.empty())
    Fail("{}: URDF has no chain (the root link '{}' has no child)", source, root->name);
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
std::vector<urdf::JointConstSharedPtr> ChainToTip(const urdf::LinkConstSharedPtr& root,
                                                  const urdf::LinkConstSharedPtr& tip,
                                                  const std::string& source) {
  std::vector<urdf::JointConstSharedPtr> chain;
  for (urdf::LinkConstSharedPtr l = tip; l && l != root; l = l->getParent()) {
    if (!l->parent_joint) Fail("{}: link '{}' has no parent joint", source, l->name);
    chain.push_back(l->parent_joint);
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

// A moving URDF joint's axis, limits, speed limit and child link radius (the caller sets its
// parent_from_origin).
Joint MovingJoint(const urdf::ModelInterface& urdf, const urdf::Joint& uj,
                  const UrdfOptions& options, const std::string& where) {
  if (uj.type != urdf::Joint::REVOLUTE && uj.type != urdf::Joint::CONTINUOUS &&
      uj.type != urdf::Joint::PRISMATIC) {
    Fail("{}: only revolute, continuous, prismatic and fixed joints form a serial arm", where);
  }
  Joint j;
  j.name = uj.name;
  j.prismatic = uj.type == urdf::Joint::PRISMATIC;
  j.axis = Eigen::Vector3d(uj.axis.x, uj.axis.y, uj.axis.z);
  if (!j.axis.allFinite() || j.axis.norm() < 1e-9)
    Fail("{}: axis must be a non-zero vector", where);
  j.axis.normalize();
  if (uj.type == urdf::Joint::CONTINUOUS) {
    j.lower = -M_PI;  // one turn either way: enough for IK, and Home() stays at 0
    j.upper = M_PI;
  } else {
    if (!uj.limits) Fail("{}: missing <limit>", where);
    j.lower = uj.limits->lower;
    j.upper = uj.limits->upper;
    if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || !(j.lower < j.upper)) {
      Fail("{}: <limit> lower must be below upper", where);
    }
  }
  j.max_velocity = options.default_max_velocity;
  if (uj.limits && uj.limits->velocity > 0 && std::isfinite(uj.limits->velocity)) {
    j.max_velocity = uj.limits->velocity;
  }
  const urdf::LinkConstSharedPtr child = urdf.getLink(uj.child_link_name);
  j.link_radius_m = child ? CollisionRadius(*child, options.default_link_radius_m)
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
  const urdf::ModelInterfaceSharedPtr urdf = ParseUrdfXml(xml, source);
  const urdf::LinkConstSharedPtr root = urdf->getRoot();
  if (!root) Fail("{}: URDF has no root link", source);
  const urdf::LinkConstSharedPtr tip = FindTip(*urdf, root, options.tip, source);
  const std::vector<urdf::JointConstSharedPtr> chain = ChainToTip(root, tip, source);

  RobotModel m;
  m.name =
      urdf->getName().empty() ? std::filesystem::path(source).stem().string() : urdf->getName();
  m.source = source;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();  // fixed joints not yet folded
  for (const auto& uj : chain) {
    const std::string where = fmt::format("{}: joint '{}'", source, uj->name);
    const Eigen::Isometry3d origin = ToEigen(uj->parent_to_joint_origin_transform);
    if (uj->type == urdf::Joint::FIXED) {
      pending = pending * origin;
      continue;
    }
    Joint j = MovingJoint(*urdf, *uj, options, where);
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
    Fail("{}: no moving joint between root link '{}' and tip link '{}'", source, root->name,
         tip->name);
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
