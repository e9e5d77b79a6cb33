#pragma once
// The ROS 2 messages pbdvr exports (common_interfaces, Humble and later), as plain structs with
// their CDR serialisers, and their `ros2msg` schema texts (the message definition followed by
// every definition it uses, each after a line of 80 '=' and "MSG: pkg/msg/Type"), so that a
// reader decodes them from the file alone. Times are nanoseconds since the session start.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace pbdvr::exporter {

struct Header {
  int64_t stamp_ns = 0;
  std::string frame_id;
};

// A pose as position and unit quaternion, kept as given so that stored values pass through
// bit for bit (an Isometry3d would round-trip the quaternion through a rotation matrix).
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  static Pose From(const Eigen::Isometry3d& t);
};

struct TransformStamped {
  Header header;
  std::string child_frame_id;
  Pose parent_from_child;  // geometry_msgs/Transform: translation, rotation
};

struct PoseStamped {
  Header header;
  Pose pose;  // in header.frame_id
};

struct JointState {
  Header header;
  std::vector<std::string> names;
  std::vector<double> positions, velocities, efforts;
};

struct Rgba {
  float r = 1, g = 1, b = 1, a = 1;
};

// visualization_msgs/Marker, the fields pbdvr fills (the rest are written empty).
struct Marker {
  enum Type : int32_t { kCube = 1, kSphere = 2, kCylinder = 3, kLineStrip = 4, kText = 9 };
  Header header;
  std::string ns;
  int32_t id = 0;
  int32_t type = kCube;
  Pose pose;  // in header.frame_id
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Rgba color;
  std::vector<Eigen::Vector3d> points;
  std::string text;
};

struct JointTrajectoryPoint {
  std::vector<double> positions, velocities;
  int64_t time_from_start_ns = 0;
};

struct JointTrajectory {
  Header header;
  std::vector<std::string> joint_names;
  std::vector<JointTrajectoryPoint> points;
};

struct Path {
  Header header;
  std::vector<PoseStamped> poses;
};

// Full type names ("sensor_msgs/msg/JointState", ...).
inline constexpr const char* kJointStateType = "sensor_msgs/msg/JointState";
inline constexpr const char* kTfMessageType = "tf2_msgs/msg/TFMessage";
inline constexpr const char* kPoseStampedType = "geometry_msgs/msg/PoseStamped";
inline constexpr const char* kStringType = "std_msgs/msg/String";
inline constexpr const char* kMarkerArrayType = "visualization_msgs/msg/MarkerArray";
inline constexpr const char* kJointTrajectoryType = "trajectory_msgs/msg/JointTrajectory";
inline constexpr const char* kPathType = "nav_msgs/msg/Path";

// The ros2msg schema text of one of the types above; throws for any other name.
std::string Ros2MsgSchema(const std::string& type);

std::vector<uint8_t> SerializeJointState(const JointState& m);
std::vector<uint8_t> SerializeTfMessage(const std::vector<TransformStamped>& transforms);
std::vector<uint8_t> SerializePoseStamped(const PoseStamped& m);
std::vector<uint8_t> SerializeString(const std::string& data);
std::vector<uint8_t> SerializeMarkerArray(const std::vector<Marker>& markers);
std::vector<uint8_t> SerializeJointTrajectory(const JointTrajectory& m);
std::vector<uint8_t> SerializePath(const Path& m);

}  // namespace pbdvr::exporter
