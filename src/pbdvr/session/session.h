#pragma once
// The session store: one SQLite file per recorded session (schema version 1, documented table
// by table in datasets/README.md). All times are int64 nanoseconds since session start; all
// lengths in metres, angles in radians. Poses are stored as 7 little-endian float64
// (x, y, z, qw, qx, qy, qz).
//
// Frames: a `frames` row (name = "transmitter", parent = "world", pose) is the fixed transform
// world_from_transmitter. Tracker samples are receiver poses in the transmitter frame
// (transmitter_from_receiver). Object poses, contacts and object initial poses are in the world.

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace pbdvr::session {

inline constexpr int kSchemaVersion = 1;

struct TimeRange {
  int64_t begin_ns = std::numeric_limits<int64_t>::min();  // inclusive
  int64_t end_ns = std::numeric_limits<int64_t>::max();    // exclusive
};

struct DeviceInfo {
  int64_t id = 0;                  // assigned by AddDevice
  std::string kind;                // "glove" or "tracker"
  std::string model;               // "CyberGlove 22", "FASTRAK", "synthetic"...
  std::string port;                // "/dev/ttyUSB0", "emulator:/tmp/glove", "synth"
  double rate_hz = 0.0;            // nominal rate
  std::string config_json = "{}";  // sensor count, stations, mask, units...
};

struct GloveSample {
  int64_t device_id = 0;
  int64_t t_ns = 0;
  std::vector<uint8_t> raw;        // the record's sensor bytes as received
  std::vector<double> angles_rad;  // calibrated joint angles, sensor order of PROTOCOLS.md
};

struct TrackerSample {
  int64_t device_id = 0;
  int station = 1;  // 1..4
  int64_t t_ns = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();             // in the transmitter frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // transmitter_from_receiver
  Eigen::Isometry3d transmitter_from_receiver() const;
};

struct Frame {
  std::string name;    // child frame, e.g. "transmitter"
  std::string parent;  // e.g. "world"
  Eigen::Isometry3d parent_from_name = Eigen::Isometry3d::Identity();
};

struct ObjectInfo {
  std::string name;
  std::string role;              // graspable, obstacle, container, table
  std::string shape;             // box, cylinder, sphere, container, plane
  std::string size_json = "{}";  // e.g. {"x":0.05,"y":0.05,"z":0.05} or {"radius":..,"height":..}
  Eigen::Isometry3d initial_pose = Eigen::Isometry3d::Identity();  // world_from_object
};

struct ObjectPose {
  int64_t t_ns = 0;
  std::string object;
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
};

struct Event {
  int64_t t_ns = 0;
  std::string kind;    // grasp, release, trial_start, trial_end, fixture_on, fixture_off, marker
  std::string object;  // may be empty
  std::string data_json = "{}";
};

struct Contact {
  int64_t t_ns = 0;
  std::string object;
  std::string hand_part;  // "thumb_distal", "index_middle", "palm", ...
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_world = Eigen::Vector3d::UnitZ();  // unit, pointing out of the object
};

struct Calibration {
  int64_t device_id = 0;
  int sensor = 0;
  double offset = 0.0;  // raw units
  double gain = 1.0;    // rad per raw unit: angle = (raw - offset) * gain
};

struct Gap {
  int64_t device_id = 0;
  int64_t t_start_ns = 0;
  int64_t t_end_ns = 0;
  std::string reason;  // "timeout", "dropped", "disconnect", ...
};

struct WriterOptions {
  bool overwrite = false;  // replace an existing file (otherwise an existing path is an error)
  // Batch tools write to a temporary and rename on Close(), so a failed command leaves nothing.
  // Live capture sets this false: the file is at its path from the start and each commit is
  // durable (WAL, synchronous=FULL), so a crash loses at most the last commit interval.
  bool atomic = true;
  int64_t commit_interval_ns = 100'000'000;  // MaybeCommit() commits at least this often
};

// Writes a session. Rows are batched in one transaction until Commit() (or MaybeCommit() after
// commit_interval_ns); Close() commits, checkpoints and (atomic mode) renames into place. The
// destructor without Close() discards an atomic file and commits a non-atomic one.
class SessionWriter {
 public:
  // Creates a new session file with the schema and meta (schema_version, created_utc).
  static std::unique_ptr<SessionWriter> Create(const std::string& path, WriterOptions options = {});
  // Opens an existing session to add rows (never atomic: rows are added in place).
  static std::unique_ptr<SessionWriter> Append(const std::string& path);
  ~SessionWriter();

  void SetMeta(const std::string& key, const std::string& value);
  int64_t AddDevice(const DeviceInfo& device);  // returns the new device id
  void AddGloveSample(const GloveSample& s);
  void AddTrackerSample(const TrackerSample& s);
  void AddFrame(const Frame& f);
  void AddObject(const ObjectInfo& o);
  void AddObjectPose(const ObjectPose& p);
  void AddEvent(const Event& e);
  void AddContact(const Contact& c);
  void AddCalibration(const Calibration& c);
  void AddGap(const Gap& g);
  // Removes derived rows (events, object_poses, contacts) so a tool can recompute them.
  void ClearDerived();

  void Commit();
  void MaybeCommit();
  void Close();
  const std::string& path() const;

  struct Impl;

 private:
  explicit SessionWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Reads a session. Opening checks that the file is a SQLite session of a schema version this
// build understands (a newer version is refused with a message naming both versions). The
// ForEach functions stream rows in time order without loading the whole file.
class SessionReader {
 public:
  explicit SessionReader(const std::string& path);
  ~SessionReader();
  SessionReader(SessionReader&&) noexcept;

  const std::string& path() const;
  int schema_version() const;
  std::map<std::string, std::string> Meta() const;
  std::vector<DeviceInfo> Devices() const;
  std::vector<Frame> Frames() const;
  std::vector<ObjectInfo> Objects() const;
  std::vector<Event> Events() const;  // time order
  std::vector<Calibration> Calibrations() const;
  std::vector<Gap> Gaps() const;

  int64_t CountGloveSamples(std::optional<int64_t> device_id = {}) const;
  int64_t CountTrackerSamples(std::optional<int64_t> device_id = {},
                              std::optional<int> station = {}) const;
  // Earliest and latest sample or event time; {0, 0} for an empty session.
  std::pair<int64_t, int64_t> TimeSpan() const;

  void ForEachGloveSample(const std::function<void(const GloveSample&)>& fn, TimeRange range = {},
                          std::optional<int64_t> device_id = {}) const;
  void ForEachTrackerSample(const std::function<void(const TrackerSample&)>& fn,
                            TimeRange range = {}, std::optional<int64_t> device_id = {},
                            std::optional<int> station = {}) const;
  void ForEachObjectPose(const std::function<void(const ObjectPose&)>& fn, TimeRange range = {},
                         const std::string& object = {}) const;
  void ForEachContact(const std::function<void(const Contact&)>& fn, TimeRange range = {}) const;

  // Convenience: collected copies (fine for a few minutes of data).
  std::vector<TrackerSample> TrackerSamples(TimeRange range = {},
                                            std::optional<int64_t> device_id = {},
                                            std::optional<int> station = {}) const;
  std::vector<GloveSample> GloveSamples(TimeRange range = {},
                                        std::optional<int64_t> device_id = {}) const;
  std::vector<ObjectPose> ObjectPoses(TimeRange range = {}, const std::string& object = {}) const;
  std::vector<Contact> Contacts(TimeRange range = {}) const;

  // parent_from_child by chaining `frames` rows (either direction); nullopt when not linked.
  std::optional<Eigen::Isometry3d> Transform(const std::string& parent,
                                             const std::string& child) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// Copies a whole session file (consistent snapshot through SQLite's backup API) to `path`.
void CopySession(const std::string& from, const std::string& to, bool overwrite);

}  // namespace pbdvr::session
