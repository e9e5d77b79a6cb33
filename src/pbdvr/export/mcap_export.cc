#include "pbdvr/export/mcap_export.h"

#include <fmt/format.h>
#include <algorithm>
#include <filesystem>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/options.h"
#include "pbdvr/export/ros2_messages.h"
#include "pbdvr/grasp/taxonomy.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/session/session.h"
#include "pbdvr/version.h"

namespace pbdvr::exporter {
namespace fs = std::filesystem;
namespace {

// rosbag2 reads each channel's QoS from this YAML (a list of offered profiles). Reliable and
// volatile for streams; transient-local for /tf_static and the scene, as tf2 and RViz expect
// for latched data. Durations are "infinite" as rosbag2 writes them.
std::string QosYaml(bool transient_local) {
  return fmt::format(
      "- history: 3\n  depth: 0\n  reliability: 1\n  durability: {}\n"
      "  deadline:\n    sec: 2147483647\n    nsec: 4294967295\n"
      "  lifespan:\n    sec: 2147483647\n    nsec: 4294967295\n  liveliness: 1\n"
      "  liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295\n"
      "  avoid_ros_namespace_conventions: false\n",
      transient_local ? 1 : 2);
}

// Messages gathered by topic, then written in time order (stable: same-time messages keep the
// order they were added in, so the bytes depend only on the input).
class Bag {
 public:
  void Add(const std::string& topic, const std::string& type, int64_t t_ns,
           std::vector<uint8_t> bytes, bool latched = false) {
    auto [it, added] = topic_index_.emplace(topic, topics_.size());
    if (added) topics_.push_back({topic, type, latched});
    if (topics_[it->second].type != type) Fail("MCAP: topic {} used with two types", topic);
    min_t_ = std::min(min_t_, t_ns);
    messages_.push_back({t_ns, it->second, std::move(bytes)});
  }

  McapExportResult Write(const McapExportOptions& options, const std::string& output) {
    std::stable_sort(messages_.begin(), messages_.end(),
                     [](const Msg& a, const Msg& b) { return a.t_ns < b.t_ns; });
    McapWriterOptions wo;
    wo.compression = options.compression;
    wo.chunk_bytes = static_cast<uint64_t>(options.chunk_kib) * 1024;
    wo.library = "pbdvr " + std::string(kVersion);
    AtomicFile file(output);
    McapWriter writer(file.stream(), wo);
    std::map<std::string, uint16_t> schemas;
    std::vector<uint16_t> channels;
    for (const auto& t : topics_) {
      if (!schemas.count(t.type)) {
        schemas[t.type] = writer.AddSchema(t.type, "ros2msg", Ros2MsgSchema(t.type));
      }
      channels.push_back(writer.AddChannel(schemas[t.type], t.topic, "cdr",
                                           {{"offered_qos_profiles", QosYaml(t.latched)}}));
    }
    // Log times are unsigned: a session with samples before t = 0 is shifted as a whole.
    const int64_t shift = min_t_ < 0 ? -min_t_ : 0;
    McapExportResult r;
    for (const auto& m : messages_) {
      writer.AddMessage(channels[m.topic], static_cast<uint64_t>(m.t_ns + shift), m.bytes);
      ++r.messages_per_topic[topics_[m.topic].topic];
    }
    writer.Finish();
    file.Commit();
    r.messages = messages_.size();
    return r;
  }

 private:
  struct Topic {
    std::string topic, type;
    bool latched;
  };
  struct Msg {
    int64_t t_ns;
    std::size_t topic;
    std::vector<uint8_t> bytes;
  };
  std::vector<Topic> topics_;
  std::map<std::string, std::size_t> topic_index_;
  std::vector<Msg> messages_;
  int64_t min_t_ = 0;
};

// CyberGlove sensor names in record order (docs/protocols.md; the grasp module's table), 22
// and 18 sensors.
std::vector<std::string> GloveJointNames(std::size_t n) {
  std::vector<std::string> k22;
  for (int j = 0; j < grasp::kNumJoints; ++j) {
    k22.emplace_back(grasp::JointNames()[static_cast<std::size_t>(j)]);
  }
  if (n == 22) return k22;
  std::vector<std::string> out;
  if (n == 18) {
    for (const auto& s : k22) {
      if (s.size() < 4 || s.compare(s.size() - 4, 4, "_dip") != 0) out.push_back(s);
    }
    return out;
  }
  for (std::size_t i = 0; i < n; ++i) out.push_back(fmt::format("sensor_{}", i));
  return out;
}

Rgba Colour(const std::string& name, float alpha) {
  static const std::map<std::string, Rgba> named = {
      {"red", {0.85f, 0.15f, 0.15f, 1}},    {"green", {0.2f, 0.7f, 0.25f, 1}},
      {"blue", {0.2f, 0.35f, 0.85f, 1}},    {"yellow", {0.95f, 0.85f, 0.2f, 1}},
      {"orange", {0.95f, 0.55f, 0.15f, 1}}, {"white", {0.95f, 0.95f, 0.95f, 1}},
      {"black", {0.1f, 0.1f, 0.1f, 1}},     {"brown", {0.55f, 0.35f, 0.2f, 1}}};
  Rgba c{0.6f, 0.6f, 0.6f, 1};
  if (auto it = named.find(name); it != named.end()) c = it->second;
  if (name.size() == 7 && name[0] == '#') {
    const unsigned v = std::stoul(name.substr(1), nullptr, 16);
    c = {((v >> 16) & 255) / 255.0f, ((v >> 8) & 255) / 255.0f, (v & 255) / 255.0f, 1};
  }
  c.a = alpha;
  return c;
}

std::vector<Marker> SceneMarkers(const scene::Scene& s) {
  std::vector<Marker> out;
  int32_t id = 0;
  for (const auto& o : s.objects) {
    Marker m;
    m.header.frame_id = "world";
    m.ns = "scene";
    m.id = id++;
    m.text = o.name;
    m.pose = Pose::From(o.world_from_object);
    m.scale = o.size_m;
    switch (o.shape) {
      case scene::Shape::kCylinder:
        m.type = Marker::kCylinder, m.scale = {2 * o.size_m.x(), 2 * o.size_m.y(), o.size_m.z()};
        break;
      case scene::Shape::kSphere:
        m.type = Marker::kSphere, m.scale = 2 * o.size_m;
        break;
      case scene::Shape::kPlane:  // a thin slab; an unbounded table is drawn 2 m wide
        m.scale = {o.size_m.x() > 0 ? o.size_m.x() : 2.0, o.size_m.y() > 0 ? o.size_m.y() : 2.0,
                   0.002};
        break;
      default:
        break;
    }
    m.color = Colour(o.colour, o.role == scene::Role::kTable ? 0.5f : 1.0f);
    out.push_back(m);
  }
  return out;
}

TransformStamped Transform(int64_t t_ns, const std::string& parent, const std::string& child,
                           const Pose& parent_from_child) {
  TransformStamped t;
  t.header.stamp_ns = t_ns;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.parent_from_child = parent_from_child;
  return t;
}

PoseStamped Stamped(int64_t t_ns, const std::string& frame, const Pose& pose) {
  PoseStamped p;
  p.header.stamp_ns = t_ns;
  p.header.frame_id = frame;
  p.pose = pose;
  return p;
}

std::string Slug(std::string s) {
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
  }
  return s;
}

void AddSession(Bag& bag, const std::string& path) {
  const session::SessionReader s(path);
  std::vector<TransformStamped> statics;
  for (const auto& f : s.Frames()) {
    statics.push_back(Transform(0, f.parent, f.name, Pose::From(f.parent_from_name)));
  }
  if (!statics.empty()) bag.Add("/tf_static", kTfMessageType, 0, SerializeTfMessage(statics), true);
  const auto objects = s.Objects();
  if (!objects.empty()) {
    const scene::Scene scene = scene::SceneFromSessionObjects(objects, path);
    bag.Add("/scene/markers", kMarkerArrayType, 0, SerializeMarkerArray(SceneMarkers(scene)), true);
  }
  int gloves = 0, trackers = 0;
  for (const auto& d : s.Devices()) (d.kind == "glove" ? gloves : trackers) += 1;
  s.ForEachGloveSample([&](const session::GloveSample& g) {
    JointState js;
    js.header = {g.t_ns, gloves > 1 ? fmt::format("glove{}", g.device_id) : "glove"};
    js.names = GloveJointNames(g.angles_rad.size());
    js.positions = g.angles_rad;
    const std::string topic =
        gloves > 1 ? fmt::format("/glove{}/joint_states", g.device_id) : "/glove/joint_states";
    bag.Add(topic, kJointStateType, g.t_ns, SerializeJointState(js));
  });
  s.ForEachTrackerSample([&](const session::TrackerSample& t) {
    const std::string prefix = trackers > 1 ? fmt::format("tracker{}_", t.device_id) : "";
    const std::string child = fmt::format("{}station{}", prefix, t.station);
    Pose p{t.position_m, t.orientation};
    bag.Add(fmt::format("/tracker/{}/pose", child), kPoseStampedType, t.t_ns,
            SerializePoseStamped(Stamped(t.t_ns, "transmitter", p)));
    bag.Add("/tf", kTfMessageType, t.t_ns,
            SerializeTfMessage({Transform(t.t_ns, "transmitter", child, p)}));
  });
  s.ForEachObjectPose([&](const session::ObjectPose& o) {
    const Pose p = Pose::From(o.world_from_object);
    bag.Add(fmt::format("/objects/{}/pose", Slug(o.object)), kPoseStampedType, o.t_ns,
            SerializePoseStamped(Stamped(o.t_ns, "world", p)));
    bag.Add("/tf", kTfMessageType, o.t_ns,
            SerializeTfMessage({Transform(o.t_ns, "world", o.object, p)}));
  });
  for (const auto& e : s.Events()) {
    Json j = {{"kind", e.kind}, {"object", e.object}, {"t_ns", e.t_ns}};
    try {
      j["data"] = Json::parse(e.data_json);
    } catch (const std::exception&) {
      j["data"] = e.data_json;
    }
    bag.Add("/events", kStringType, e.t_ns, SerializeString(j.dump()));
  }
  for (const auto& g : s.Gaps()) {
    Json j = {{"device_id", g.device_id},
              {"t_start_ns", g.t_start_ns},
              {"t_end_ns", g.t_end_ns},
              {"reason", g.reason}};
    bag.Add("/gaps", kStringType, g.t_start_ns, SerializeString(j.dump()));
  }
}

int64_t Ns(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e9)); }

// The joint trajectory and joint states of a `robot` object ({"joint_names", "t", "q"}).
void AddJoints(Bag& bag, const std::string& prefix, const Json& robot, const std::string& src) {
  const auto names = JsonRequire(robot, "joint_names", src).get<std::vector<std::string>>();
  const auto t = JsonRequire(robot, "t", src).get<std::vector<double>>();
  const auto q = JsonRequire(robot, "q", src).get<std::vector<std::vector<double>>>();
  if (t.size() != q.size()) Fail("{}: 't' and 'q' differ in length", src);
  JointTrajectory jt;
  jt.header.frame_id = "base";
  jt.joint_names = names;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (q[i].size() != names.size())
      Fail("{}: q[{}] has {} values, not {}", src, i, q[i].size(), names.size());
    jt.points.push_back({q[i], {}, Ns(t[i])});
    JointState js;
    js.header = {Ns(t[i]), "base"};
    js.names = names;
    js.positions = q[i];
    bag.Add(prefix + "/joint_states", kJointStateType, Ns(t[i]), SerializeJointState(js));
  }
  bag.Add(prefix + "/joint_trajectory", kJointTrajectoryType, 0, SerializeJointTrajectory(jt),
          true);
}

void AddTrajectory(Bag& bag, const std::string& prefix, const std::string& path) {
  const Json j = ReadJsonFile(path);
  const std::string frame = j.value("frame", "world");
  Path p;
  p.header.frame_id = frame;
  for (const auto& w : JsonRequire(j, "waypoints", path)) {
    PoseStamped ps;
    ps.header = {Ns(JsonNumber(w, "t", path)), frame};
    ps.pose.position = {JsonNumber(w, "x", path), JsonNumber(w, "y", path),
                        JsonNumber(w, "z", path)};
    p.poses.push_back(ps);
    bag.Add(prefix + "/pose", kPoseStampedType, ps.header.stamp_ns, SerializePoseStamped(ps));
  }
  bag.Add(prefix + "/path", kPathType, 0, SerializePath(p), true);
  if (j.contains("robot") && j["robot"].is_object()) AddJoints(bag, prefix, j["robot"], path);
}

void AddLearn(Bag& bag, const std::string& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("trajectory_", 0) == 0 && e.path().extension() == ".json") files.push_back(e);
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) Fail("{}: a learn folder without trajectory_*.json", dir);
  for (const auto& f : files) {
    AddTrajectory(bag, "/learn/" + Slug(f.stem().string()), f.string());
  }
  const Json summary = ReadJsonFile((fs::path(dir) / "summary.json").string());
  bag.Add("/learn/summary", kStringType, 0, SerializeString(summary.dump()), true);
}

void AddSimulate(Bag& bag, const std::string& dir) {
  const std::string joints = (fs::path(dir) / "joints.json").string();
  AddJoints(bag, "/simulate", ReadJsonFile(joints), joints);
  const fs::path verdict = fs::path(dir) / "verdict.json";
  if (fs::exists(verdict)) {
    bag.Add("/simulate/verdict", kStringType, 0,
            SerializeString(ReadJsonFile(verdict.string()).dump()), true);
  }
  const fs::path repaired = fs::path(dir) / "repaired_trajectory.json";
  if (fs::exists(repaired)) AddTrajectory(bag, "/simulate/repaired", repaired.string());
}

}  // namespace

std::string McapExportOptions::Check() const {
  if (ToString(compression).empty()) {
    return fmt::format("mcap.compression must be zstd, lz4 or none, not {}",
                       static_cast<int>(compression));
  }
  if (chunk_kib < 1 || chunk_kib > 1024 * 1024) return "mcap.chunk_kib must be in 1..1048576";
  return {};
}

void McapExportOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.AddEnum(section, "compression", &compression, kMcapCompressionNames, "MCAP chunk compression");
  r.Add(section, "chunk_kib", &chunk_kib,
        "uncompressed size at which an MCAP chunk is closed (KiB)");
}

std::string ToString(McapSource s) {
  switch (s) {
    case McapSource::kSession:
      return "session";
    case McapSource::kLearn:
      return "learn output";
    case McapSource::kSimulate:
      return "simulate output";
    case McapSource::kTrajectory:
      return "trajectory";
  }
  return "?";
}

McapSource DetectMcapSource(const std::string& path) {
  const fs::path p(path);
  if (fs::is_directory(p)) {
    if (fs::exists(p / "joints.json")) return McapSource::kSimulate;
    if (fs::exists(p / "summary.json")) return McapSource::kLearn;
    Fail(
        "{} is a folder but neither a learn output (summary.json) nor a simulate output "
        "(joints.json)",
        path);
  }
  RequireRegularFile(path, "a session file, a trajectory JSON or an output folder");
  if (p.extension() == ".json") return McapSource::kTrajectory;
  return McapSource::kSession;
}

McapExportResult ExportMcap(const McapExportOptions& options, const std::string& input,
                            const std::string& output) {
  if (std::string why = options.Check(); !why.empty()) Fail("{}", why);
  Bag bag;
  const McapSource source = DetectMcapSource(input);
  switch (source) {
    case McapSource::kSession:
      AddSession(bag, input);
      break;
    case McapSource::kLearn:
      AddLearn(bag, input);
      break;
    case McapSource::kSimulate:
      AddSimulate(bag, input);
      break;
    case McapSource::kTrajectory:
      AddTrajectory(bag, "/trajectory", input);
      break;
  }
  McapExportResult r = bag.Write(options, output);
  r.source = source;
  r.summary = fmt::format("{} messages on {} topics from the {} {} ({} compression)", r.messages,
                          r.messages_per_topic.size(), ToString(source), input,
                          ToString(options.compression));
  return r;
}

}  // namespace pbdvr::exporter
