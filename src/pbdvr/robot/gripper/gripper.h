#pragma once
// Robot grippers of the thesis's robot library (section 2.3.1): the parallel-jaw gripper, the
// Barrett hand (section 5.4.1) and the ASI gripper (three fingers at 120 deg). A gripper is a
// palm and a set of fingers, each a short serial chain in the flange frame driven by ONE closure
// value (0 open .. 1 closed: every finger joint moves linearly from its open to its closed
// value, which is also how the Barrett's coupled distal joint follows its proximal one) plus,
// for the Barrett, the symmetric spread of fingers 1 and 2. Files: datasets/robots/<name>.json,
// format in datasets/README.md "Robot models: URDF, grippers, compositions".

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace pbdvr::robot {

struct FingerJoint {
  enum class Type { kFixed, kRevolute, kPrismatic };
  Type type = Type::kFixed;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();   // unit, in the frame before the joint
  double open_value = 0.0;                           // rad or m at closure 0
  double closed_value = 0.0;                         // rad or m at closure 1
  Eigen::Vector3d link_m = Eigen::Vector3d::Zero();  // to the next joint (or the tip), moved frame
  double radius_m = 0.01;                            // capsule radius of that link
  double Value(double closure) const { return open_value + closure * (closed_value - open_value); }
};

struct Finger {
  std::string name;
  // The finger's base in the flange frame at spread 0: x points away from the palm centre,
  // z along the approach direction.
  Eigen::Isometry3d flange_from_base = Eigen::Isometry3d::Identity();
  double spread_sign = 0.0;  // the base turns about its z axis by spread_sign * spread
  std::vector<FingerJoint> joints;
};

struct Gripper {
  std::string name;
  std::string source;  // file it came from
  std::string kind;    // "parallel_jaw", "barrett", "asi"
  std::string description;
  // Where a held object's centre sits (and the arm's tool frame when mounted).
  Eigen::Isometry3d flange_from_tcp = Eigen::Isometry3d::Identity();
  // The palm as one capsule, segment ends in the flange frame.
  Eigen::Vector3d palm_a_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d palm_b_m = Eigen::Vector3d::Zero();
  double palm_radius_m = 0.0;
  std::vector<Finger> fingers;
  double spread_lower_rad = 0.0;  // both 0 without a spread joint
  double spread_upper_rad = 0.0;
  double default_spread_rad = 0.0;
  // Smallest circle around the fingertips (projected on the plane normal to the TCP's z axis)
  // at closure 0 and the default spread: the widest object the fingers can close on, measured
  // between fingertip centre lines (subtract 2 x fingertip radius for the free width).
  double max_opening_m = 0.0;
};

struct GripperSegment {
  Eigen::Vector3d a_m = Eigen::Vector3d::Zero();  // flange frame
  Eigen::Vector3d b_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  std::string part;  // "palm", "finger 1 link 2"
};

// Joint points of every finger (base, each joint, tip) in the flange frame. closure is clamped
// to [0, 1] and spread to the spread limits; NaN throws pbdvr::Error.
std::vector<std::vector<Eigen::Vector3d>> FingerPoints(const Gripper& gripper, double closure,
                                                       double spread_rad);
std::vector<Eigen::Vector3d> FingerTips(const Gripper& gripper, double closure, double spread_rad);
// Each finger at its own closure (one value per finger, in the file's order): the Barrett's
// three flexions are independent motors (F1, F2, F3 = thumb), the ASI's fingers too.
std::vector<std::vector<Eigen::Vector3d>> FingerPoints(const Gripper& gripper,
                                                       const std::vector<double>& closures,
                                                       double spread_rad);
// Palm and finger links (zero-length links left out), flange frame.
std::vector<GripperSegment> GripperSegments(const Gripper& gripper, double closure,
                                            double spread_rad);
// The max_opening_m definition evaluated at a closure and spread.
double FingertipSpan(const Gripper& gripper, double closure, double spread_rad);

// "parallel_jaw", "barrett", "asi" (datasets/robots/<name>.json) or a path. Throws pbdvr::Error
// naming the file and field, or CheckGripperName's text for an unknown name.
Gripper LoadGripper(const std::string& name_or_path);
// Empty when `name_or_path` is an existing file or a known gripper, else the one-line message
// listing the known grippers.
std::string CheckGripperName(const std::string& name_or_path);
std::vector<std::string> KnownGrippers();

}  // namespace pbdvr::robot
