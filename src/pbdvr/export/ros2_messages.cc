#include "pbdvr/export/ros2_messages.h"

#include <map>
#include <set>

#include "pbdvr/core/error.h"
#include "pbdvr/export/cdr.h"

namespace pbdvr::exporter {
namespace {

// Message definitions, field lines only, as in common_interfaces. Fields name their types as
// pkg/Type (the form rosbag2 writes), the schema's own name is pkg/msg/Type.
struct Definition {
  const char* text;
  std::vector<std::string> uses;
};

const std::map<std::string, Definition>& Definitions() {
  static const std::map<std::string, Definition> defs = {
      {"builtin_interfaces/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"builtin_interfaces/Duration", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/Header",
       {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/Time"}}},
      {"std_msgs/String", {"string data\n", {}}},
      {"std_msgs/ColorRGBA", {"float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n", {}}},
      {"geometry_msgs/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Quaternion", {"float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n", {}}},
      {"geometry_msgs/Pose",
       {"geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
        {"geometry_msgs/Point", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/Transform",
       {"geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
        {"geometry_msgs/Vector3", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/TransformStamped",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
        {"std_msgs/Header", "geometry_msgs/Transform"}}},
      {"geometry_msgs/PoseStamped",
       {"std_msgs/Header header\ngeometry_msgs/Pose pose\n",
        {"std_msgs/Header", "geometry_msgs/Pose"}}},
      {"sensor_msgs/JointState",
       {"std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n"
        "float64[] effort\n",
        {"std_msgs/Header"}}},
      {"sensor_msgs/CompressedImage",
       {"std_msgs/Header header\nstring format\nuint8[] data\n", {"std_msgs/Header"}}},
      {"tf2_msgs/TFMessage",
       {"geometry_msgs/TransformStamped[] transforms\n", {"geometry_msgs/TransformStamped"}}},
      {"visualization_msgs/UVCoordinate", {"float32 u\nfloat32 v\n", {}}},
      {"visualization_msgs/MeshFile", {"string filename\nuint8[] data\n", {}}},
      {"visualization_msgs/Marker",
       {"std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\n"
        "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\n"
        "builtin_interfaces/Duration lifetime\nbool frame_locked\n"
        "geometry_msgs/Point[] points\nstd_msgs/ColorRGBA[] colors\nstring texture_resource\n"
        "sensor_msgs/CompressedImage texture\n"
        "visualization_msgs/UVCoordinate[] uv_coordinates\nstring text\n"
        "string mesh_resource\nvisualization_msgs/MeshFile mesh_file\n"
        "bool mesh_use_embedded_materials\n",
        {"std_msgs/Header", "geometry_msgs/Pose", "geometry_msgs/Vector3", "std_msgs/ColorRGBA",
         "builtin_interfaces/Duration", "geometry_msgs/Point", "sensor_msgs/CompressedImage",
         "visualization_msgs/UVCoordinate", "visualization_msgs/MeshFile"}}},
      {"visualization_msgs/MarkerArray",
       {"visualization_msgs/Marker[] markers\n", {"visualization_msgs/Marker"}}},
      {"trajectory_msgs/JointTrajectoryPoint",
       {"float64[] positions\nfloat64[] velocities\nfloat64[] accelerations\n"
        "float64[] effort\nbuiltin_interfaces/Duration time_from_start\n",
        {"builtin_interfaces/Duration"}}},
      {"trajectory_msgs/JointTrajectory",
       {"std_msgs/Header header\nstring[] joint_names\n"
        "trajectory_msgs/JointTrajectoryPoint[] points\n",
        {"std_msgs/Header", "trajectory_msgs/JointTrajectoryPoint"}}},
      {"nav_msgs/Path",
       {"std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
        {"std_msgs/Header", "geometry_msgs/PoseStamped"}}},
  };
  return defs;
}

void CollectUses(const std::string& type, std::vector<std::string>* order,
                 std::set<std::string>* seen) {
  for (const auto& dep : Definitions().at(type).uses) {
    if (!seen->insert(dep).second) continue;
    order->push_back(dep);
    CollectUses(dep, order, seen);
  }
}

void Time(CdrWriter& w, int64_t t_ns) {
  int64_t sec = t_ns / 1'000'000'000;
  int64_t nsec = t_ns % 1'000'000'000;
  if (nsec < 0) nsec += 1'000'000'000, sec -= 1;
  w.Int32(static_cast<int32_t>(sec));
  w.Uint32(static_cast<uint32_t>(nsec));
}

void WriteHeader(CdrWriter& w, const Header& h) {
  Time(w, h.stamp_ns);
  w.String(h.frame_id);
}

void Vector3(CdrWriter& w, const Eigen::Vector3d& v) {
  w.Float64(v.x()), w.Float64(v.y()), w.Float64(v.z());
}

void Quaternion(CdrWriter& w, const Eigen::Quaterniond& q) {
  w.Float64(q.x()), w.Float64(q.y()), w.Float64(q.z()), w.Float64(q.w());
}

void WritePose(CdrWriter& w, const Pose& p) {
  Vector3(w, p.position);
  Quaternion(w, p.orientation);
}

void Strings(CdrWriter& w, const std::vector<std::string>& v) {
  w.SequenceLength(static_cast<uint32_t>(v.size()));
  for (const auto& s : v) w.String(s);
}

void WritePoseStamped(CdrWriter& w, const PoseStamped& m) {
  WriteHeader(w, m.header);
  WritePose(w, m.pose);
}

void WriteMarker(CdrWriter& w, const Marker& m) {
  WriteHeader(w, m.header);
  w.String(m.ns);
  w.Int32(m.id);
  w.Int32(m.type);
  w.Int32(0);  // ADD
  WritePose(w, m.pose);
  Vector3(w, m.scale);
  w.Float32(m.color.r), w.Float32(m.color.g), w.Float32(m.color.b), w.Float32(m.color.a);
  Time(w, 0);     // lifetime 0: forever
  w.Bool(false);  // frame_locked
  w.SequenceLength(static_cast<uint32_t>(m.points.size()));
  for (const auto& p : m.points) Vector3(w, p);
  w.SequenceLength(0);  // colors
  w.String("");         // texture_resource
  WriteHeader(w, {});   // texture: header, format, data
  w.String("");
  w.SequenceLength(0);
  w.SequenceLength(0);  // uv_coordinates
  w.String(m.text);
  w.String("");  // mesh_resource
  w.String("");  // mesh_file: filename, data
  w.SequenceLength(0);
  w.Bool(false);  // mesh_use_embedded_materials
}

}  // namespace

Pose Pose::From(const Eigen::Isometry3d& t) {
  Pose p;
  p.position = t.translation();
  p.orientation = Eigen::Quaterniond(t.rotation());
  return p;
}

std::string Ros2MsgSchema(const std::string& type) {
  std::string key = type;
  if (auto p = key.find("/msg/"); p != std::string::npos) key.erase(p, 4);
  if (!Definitions().count(key)) Fail("no ROS 2 message definition for '{}'", type);
  std::string text = Definitions().at(key).text;
  std::vector<std::string> order;
  std::set<std::string> seen{key};
  CollectUses(key, &order, &seen);
  for (const auto& dep : order) {
    // Appended piece by piece: GCC 12 warns (-Warray-bounds, a false positive) on a chain of
    // std::string operator+ that starts from a temporary.
    text.append(80, '=').append("\nMSG: ").append(dep).append("\n").append(
        Definitions().at(dep).text);
  }
  return text;
}

std::vector<uint8_t> SerializeJointState(const JointState& m) {
  CdrWriter w;
  WriteHeader(w, m.header);
  Strings(w, m.names);
  w.Float64Sequence(m.positions);
  w.Float64Sequence(m.velocities);
  w.Float64Sequence(m.efforts);
  return w.Take();
}

std::vector<uint8_t> SerializeTfMessage(const std::vector<TransformStamped>& transforms) {
  CdrWriter w;
  w.SequenceLength(static_cast<uint32_t>(transforms.size()));
  for (const auto& t : transforms) {
    WriteHeader(w, t.header);
    w.String(t.child_frame_id);
    WritePose(w, t.parent_from_child);  // Transform: translation (Vector3) then rotation
  }
  return w.Take();
}

std::vector<uint8_t> SerializePoseStamped(const PoseStamped& m) {
  CdrWriter w;
  WritePoseStamped(w, m);
  return w.Take();
}

std::vector<uint8_t> SerializeString(const std::string& data) {
  CdrWriter w;
  w.String(data);
  return w.Take();
}

std::vector<uint8_t> SerializeMarkerArray(const std::vector<Marker>& markers) {
  CdrWriter w;
  w.SequenceLength(static_cast<uint32_t>(markers.size()));
  for (const auto& m : markers) WriteMarker(w, m);
  return w.Take();
}

std::vector<uint8_t> SerializeJointTrajectory(const JointTrajectory& m) {
  CdrWriter w;
  WriteHeader(w, m.header);
  Strings(w, m.joint_names);
  w.SequenceLength(static_cast<uint32_t>(m.points.size()));
  for (const auto& p : m.points) {
    w.Float64Sequence(p.positions);
    w.Float64Sequence(p.velocities);
    w.Float64Sequence({});  // accelerations
    w.Float64Sequence({});  // effort
    Time(w, p.time_from_start_ns);
  }
  return w.Take();
}

std::vector<uint8_t> SerializePath(const Path& m) {
  CdrWriter w;
  WriteHeader(w, m.header);
  w.SequenceLength(static_cast<uint32_t>(m.poses.size()));
  for (const auto& p : m.poses) WritePoseStamped(w, p);
  return w.Take();
}

}  // namespace pbdvr::exporter
