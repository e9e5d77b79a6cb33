#include "pbdvr/session/session.h"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <deque>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/session/schema.h"
#include "pbdvr/session/sqlite_db.h"

namespace pbdvr::session {
namespace fs = std::filesystem;
using internal::Database;
using internal::PackDoubles;
using internal::Statement;
using internal::UnpackDoubles;

namespace {

std::vector<uint8_t> PackPose(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d t = pose.translation();
  Eigen::Quaterniond q(pose.rotation());
  q.normalize();
  const double v[7] = {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()};
  return PackDoubles(v, 7);
}

Eigen::Isometry3d UnpackPose(const std::vector<uint8_t>& blob, const std::string& path,
                             const std::string& what) {
  const auto v = UnpackDoubles(blob, 7, path, what);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  // Stored quaternions are unit; a damaged one is reported by `validate`, here it is normalised
  // so that readers never build a non-rigid transform.
  if (q.norm() > 0) q.normalize();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return pose;
}

std::vector<uint8_t> PackVec3(const Eigen::Vector3d& v) { return PackDoubles(v.data(), 3); }

Eigen::Vector3d UnpackVec3(const std::vector<uint8_t>& blob, const std::string& path,
                           const std::string& what) {
  const auto v = UnpackDoubles(blob, 3, path, what);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Appends "AND col >= ? AND col < ?" style filters; returns the SQL suffix.
struct Filter {
  std::string sql;
  std::vector<int64_t> args;
  void Add(const std::string& clause, int64_t v) {
    sql += (sql.empty() ? " WHERE " : " AND ") + clause;
    args.push_back(v);
  }
  void Range(const std::string& col, const TimeRange& r) {
    if (r.begin_ns != std::numeric_limits<int64_t>::min()) Add(col + " >= ?", r.begin_ns);
    if (r.end_ns != std::numeric_limits<int64_t>::max()) Add(col + " < ?", r.end_ns);
  }
  void BindTo(Statement& s, int first = 1) const {
    for (size_t i = 0; i < args.size(); ++i) s.Bind(first + static_cast<int>(i), args[i]);
  }
};

int ReadSchemaVersion(Database& db) {
  // Reading sqlite_master is the first access: a non-SQLite file fails here.
  Statement has_meta =
      db.Prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'");
  has_meta.Step();
  if (has_meta.Int(0) == 0) Fail("{}: not a pbdvr session (no 'meta' table)", db.path());
  Statement s = db.Prepare("SELECT value FROM meta WHERE key = 'schema_version'");
  if (!s.Step()) Fail("{}: not a pbdvr session (no schema_version in meta)", db.path());
  const std::string text = s.Text(0);
  int version = 0;
  try {
    version = std::stoi(text);
  } catch (...) {
    Fail("{}: schema_version '{}' is not a number", db.path(), text);
  }
  if (version > kSchemaVersion) {
    Fail(
        "{}: session schema version {} is newer than this pbdvr understands ({}); "
        "upgrade pbdvr",
        db.path(), version, kSchemaVersion);
  }
  if (version < 1) Fail("{}: invalid session schema version {}", db.path(), version);
  return version;
}

}  // namespace

Eigen::Isometry3d TrackerSample::transmitter_from_receiver() const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = orientation.normalized().toRotationMatrix();
  pose.translation() = position_m;
  return pose;
}

// ---------------------------------------------------------------------------------------------
// Writer

struct SessionWriter::Impl {
  std::unique_ptr<AtomicPath> atomic;  // set in atomic mode
  std::string path;                    // final path
  std::unique_ptr<Database> db;
  WriterOptions options;
  bool in_transaction = false;
  bool closed = false;
  std::chrono::steady_clock::time_point last_commit = std::chrono::steady_clock::now();
  std::unique_ptr<Statement> glove, tracker, object_pose, event, contact;

  void Begin() {
    if (!in_transaction) {
      db->Exec("BEGIN");
      in_transaction = true;
    }
  }
  void Prepare() {
    glove = std::make_unique<Statement>(
        db->Prepare("INSERT INTO glove_samples(device_id, t_ns, raw, angles) VALUES (?, ?, ?, ?)"));
    tracker = std::make_unique<Statement>(
        db->Prepare("INSERT INTO tracker_samples(device_id, station, t_ns, x, y, z, qw, qx, qy, "
                    "qz) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"));
    object_pose = std::make_unique<Statement>(
        db->Prepare("INSERT INTO object_poses(t_ns, object, pose) VALUES (?, ?, ?)"));
    event = std::make_unique<Statement>(
        db->Prepare("INSERT INTO events(t_ns, kind, object, data_json) VALUES (?, ?, ?, ?)"));
    contact = std::make_unique<Statement>(db->Prepare(
        "INSERT INTO contacts(t_ns, object, hand_part, point, normal) VALUES (?, ?, ?, ?, ?)"));
  }
  void Finalize() {
    glove.reset(), tracker.reset(), object_pose.reset(), event.reset(), contact.reset();
  }
};

SessionWriter::SessionWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

std::unique_ptr<SessionWriter> SessionWriter::Create(const std::string& path,
                                                     WriterOptions options) {
  if (path.empty()) throw Error("empty session path");
  if (fs::exists(path)) {
    if (!options.overwrite) Fail("{}: already exists (use --overwrite to replace it)", path);
    if (fs::is_directory(path)) Fail("{}: is a folder, not a session file", path);
  }
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->options = options;
  std::string db_path = path;
  if (options.atomic) {
    impl->atomic = std::make_unique<AtomicPath>(path);
    db_path = impl->atomic->temp_path();
  } else {
    std::error_code ec;
    for (const char* side : {"", "-wal", "-shm", "-journal"}) fs::remove(path + side, ec);
    if (fs::path(path).has_parent_path()) fs::create_directories(fs::path(path).parent_path(), ec);
  }
  impl->db = std::make_unique<Database>(db_path, Database::Mode::kCreate);
  impl->db->Exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;");
  impl->db->Exec(std::string("BEGIN;") + internal::kSchemaSql + "COMMIT;");
  impl->Prepare();
  std::unique_ptr<SessionWriter> w(new SessionWriter(std::move(impl)));
  w->SetMeta("schema_version", std::to_string(kSchemaVersion));
  w->SetMeta("created_utc", UtcNow());
  w->Commit();
  return w;
}

std::unique_ptr<SessionWriter> SessionWriter::Append(const std::string& path) {
  if (!fs::exists(path)) Fail("{}: no such session file", path);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->options.atomic = false;
  impl->db = std::make_unique<Database>(path, Database::Mode::kReadWrite);
  ReadSchemaVersion(*impl->db);
  impl->db->Exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;");
  impl->Prepare();
  return std::unique_ptr<SessionWriter>(new SessionWriter(std::move(impl)));
}

SessionWriter::~SessionWriter() {
  if (!impl_ || impl_->closed) return;
  try {
    if (impl_->options.atomic) {
      // Not closed: the command failed. Drop everything; AtomicPath removes the temporary.
      impl_->Finalize();
      impl_->db->Close();
    } else {
      Close();
    }
  } catch (...) {
    // Destructors must not throw; a non-atomic file keeps its last commit.
  }
}

const std::string& SessionWriter::path() const { return impl_->path; }

void SessionWriter::SetMeta(const std::string& key, const std::string& value) {
  impl_->Begin();
  impl_->db->Prepare("INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)")
      .Bind(1, key)
      .Bind(2, value)
      .Run();
}

int64_t SessionWriter::AddDevice(const DeviceInfo& d) {
  impl_->Begin();
  impl_->db
      ->Prepare("INSERT INTO devices(kind, model, port, rate_hz, config_json) VALUES (?,?,?,?,?)")
      .Bind(1, d.kind)
      .Bind(2, d.model)
      .Bind(3, d.port)
      .Bind(4, d.rate_hz)
      .Bind(5, d.config_json)
      .Run();
  return sqlite3_last_insert_rowid(impl_->db->handle());
}

void SessionWriter::AddGloveSample(const GloveSample& s) {
  impl_->Begin();
  const auto angles = PackDoubles(s.angles_rad.data(), s.angles_rad.size());
  impl_->glove->Bind(1, s.device_id).Bind(2, s.t_ns);
  impl_->glove->BindBlob(3, s.raw.data(), s.raw.size());
  impl_->glove->BindBlob(4, angles.data(), angles.size());
  impl_->glove->Run();
}

void SessionWriter::AddTrackerSample(const TrackerSample& s) {
  impl_->Begin();
  Statement& st = *impl_->tracker;
  st.Bind(1, s.device_id).Bind(2, static_cast<int64_t>(s.station)).Bind(3, s.t_ns);
  st.Bind(4, s.position_m.x()).Bind(5, s.position_m.y()).Bind(6, s.position_m.z());
  st.Bind(7, s.orientation.w()).Bind(8, s.orientation.x()).Bind(9, s.orientation.y());
  st.Bind(10, s.orientation.z());
  st.Run();
}

void SessionWriter::AddFrame(const Frame& f) {
  impl_->Begin();
  const auto pose = PackPose(f.parent_from_name);
  impl_->db->Prepare("INSERT OR REPLACE INTO frames(name, parent, pose) VALUES (?, ?, ?)")
      .Bind(1, f.name)
      .Bind(2, f.parent)
      .BindBlob(3, pose.data(), pose.size())
      .Run();
}

void SessionWriter::AddObject(const ObjectInfo& o) {
  impl_->Begin();
  const auto pose = PackPose(o.initial_pose);
  impl_->db
      ->Prepare(
          "INSERT OR REPLACE INTO objects(name, role, shape, size_json, initial_pose) "
          "VALUES (?, ?, ?, ?, ?)")
      .Bind(1, o.name)
      .Bind(2, o.role)
      .Bind(3, o.shape)
      .Bind(4, o.size_json)
      .BindBlob(5, pose.data(), pose.size())
      .Run();
}

void SessionWriter::AddObjectPose(const ObjectPose& p) {
  impl_->Begin();
  const auto pose = PackPose(p.world_from_object);
  impl_->object_pose->Bind(1, p.t_ns).Bind(2, p.object).BindBlob(3, pose.data(), pose.size());
  impl_->object_pose->Run();
}

void SessionWriter::AddEvent(const Event& e) {
  impl_->Begin();
  impl_->event->Bind(1, e.t_ns).Bind(2, e.kind).Bind(3, e.object).Bind(4, e.data_json);
  impl_->event->Run();
}

void SessionWriter::AddContact(const Contact& c) {
  impl_->Begin();
  const auto p = PackVec3(c.point_world);
  const auto n = PackVec3(c.normal_world);
  impl_->contact->Bind(1, c.t_ns).Bind(2, c.object).Bind(3, c.hand_part);
  impl_->contact->BindBlob(4, p.data(), p.size()).BindBlob(5, n.data(), n.size());
  impl_->contact->Run();
}

void SessionWriter::AddCalibration(const Calibration& c) {
  impl_->Begin();
  impl_->db->Prepare("INSERT INTO calibration(device_id, sensor, offset, gain) VALUES (?, ?, ?, ?)")
      .Bind(1, c.device_id)
      .Bind(2, static_cast<int64_t>(c.sensor))
      .Bind(3, c.offset)
      .Bind(4, c.gain)
      .Run();
}

void SessionWriter::AddGap(const Gap& g) {
  impl_->Begin();
  impl_->db
      ->Prepare("INSERT INTO gaps(device_id, t_start_ns, t_end_ns, reason) VALUES (?, ?, ?, ?)")
      .Bind(1, g.device_id)
      .Bind(2, g.t_start_ns)
      .Bind(3, g.t_end_ns)
      .Bind(4, g.reason)
      .Run();
}

void SessionWriter::ClearDerived() {
  impl_->Begin();
  impl_->db->Exec("DELETE FROM events; DELETE FROM object_poses; DELETE FROM contacts;");
}

void SessionWriter::Commit() {
  if (impl_->in_transaction) {
    impl_->in_transaction = false;  // a failed COMMIT leaves SQLite to roll back
    impl_->db->Exec("COMMIT");
  }
  impl_->last_commit = std::chrono::steady_clock::now();
}

void SessionWriter::MaybeCommit() {
  const auto now = std::chrono::steady_clock::now();
  if (now - impl_->last_commit >= std::chrono::nanoseconds(impl_->options.commit_interval_ns)) {
    Commit();
  }
}

void SessionWriter::Close() {
  if (impl_->closed) return;
  Commit();
  impl_->Finalize();
  // A finished session is one self-contained file: fold the WAL back in.
  impl_->db->Exec("PRAGMA wal_checkpoint(TRUNCATE); PRAGMA journal_mode=DELETE;");
  impl_->db->Close();
  impl_->closed = true;
  if (impl_->atomic) impl_->atomic->Commit();
}

// ---------------------------------------------------------------------------------------------
// Reader

struct SessionReader::Impl {
  std::string path;
  std::unique_ptr<Database> db;
  int version = 0;
};

SessionReader::SessionReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  std::error_code ec;
  // One place decides what may be opened: no folders, FIFOs or devices (SQLite would block on
  // a FIFO or read /dev/zero forever).
  RequireRegularFile(path, "a session file (.db)");
  if (fs::file_size(path, ec) == 0) Fail("{}: empty file, not a session", path);
  // Read-write when allowed, so that SQLite can recover a WAL left by a crashed capture.
  const bool writable = ::access(path.c_str(), W_OK) == 0 &&
                        ::access(fs::absolute(path).parent_path().c_str(), W_OK) == 0;
  impl_->db = std::make_unique<Database>(
      path, writable ? Database::Mode::kReadWrite : Database::Mode::kReadOnly);
  impl_->version = ReadSchemaVersion(*impl_->db);
  // Check the tables this version needs, so a damaged file fails here with one message.
  static const char* kTables[] = {"meta",     "devices",     "glove_samples", "tracker_samples",
                                  "frames",   "objects",     "object_poses",  "events",
                                  "contacts", "calibration", "gaps"};
  std::set<std::string> have;
  Statement s = impl_->db->Prepare("SELECT name FROM sqlite_master WHERE type = 'table'");
  while (s.Step()) have.insert(s.Text(0));
  for (const char* t : kTables) {
    if (!have.count(t))
      Fail("{}: session file lacks table '{}' (damaged or not a session)", path, t);
  }
}

SessionReader::~SessionReader() = default;
SessionReader::SessionReader(SessionReader&&) noexcept = default;

const std::string& SessionReader::path() const { return impl_->path; }
int SessionReader::schema_version() const { return impl_->version; }

std::map<std::string, std::string> SessionReader::Meta() const {
  std::map<std::string, std::string> m;
  Statement s = impl_->db->Prepare("SELECT key, value FROM meta");
  while (s.Step()) m[s.Text(0)] = s.Text(1);
  return m;
}

std::vector<DeviceInfo> SessionReader::Devices() const {
  std::vector<DeviceInfo> out;
  Statement s = impl_->db->Prepare(
      "SELECT id, kind, model, port, rate_hz, config_json FROM devices ORDER BY id");
  while (s.Step()) {
    out.push_back({s.Int(0), s.Text(1), s.Text(2), s.Text(3), s.Real(4), s.Text(5)});
  }
  return out;
}

std::vector<Frame> SessionReader::Frames() const {
  std::vector<Frame> out;
  Statement s = impl_->db->Prepare("SELECT name, parent, pose FROM frames ORDER BY rowid");
  while (s.Step()) {
    out.push_back({s.Text(0), s.Text(1), UnpackPose(s.Blob(2), impl_->path, "frame pose")});
  }
  return out;
}

std::vector<ObjectInfo> SessionReader::Objects() const {
  std::vector<ObjectInfo> out;
  Statement s = impl_->db->Prepare(
      "SELECT name, role, shape, size_json, initial_pose FROM objects ORDER BY rowid");
  while (s.Step()) {
    out.push_back({s.Text(0), s.Text(1), s.Text(2), s.Text(3),
                   UnpackPose(s.Blob(4), impl_->path, "object initial pose")});
  }
  return out;
}

std::vector<Event> SessionReader::Events() const {
  std::vector<Event> out;
  Statement s =
      impl_->db->Prepare("SELECT t_ns, kind, object, data_json FROM events ORDER BY t_ns, rowid");
  while (s.Step()) out.push_back({s.Int(0), s.Text(1), s.Text(2), s.Text(3)});
  return out;
}

std::vector<Calibration> SessionReader::Calibrations() const {
  std::vector<Calibration> out;
  Statement s = impl_->db->Prepare(
      "SELECT device_id, sensor, offset, gain FROM calibration ORDER BY device_id, sensor");
  while (s.Step()) out.push_back({s.Int(0), static_cast<int>(s.Int(1)), s.Real(2), s.Real(3)});
  return out;
}

std::vector<Gap> SessionReader::Gaps() const {
  std::vector<Gap> out;
  Statement s = impl_->db->Prepare(
      "SELECT device_id, t_start_ns, t_end_ns, reason FROM gaps ORDER BY t_start_ns, rowid");
  while (s.Step()) out.push_back({s.Int(0), s.Int(1), s.Int(2), s.Text(3)});
  return out;
}

int64_t SessionReader::CountGloveSamples(std::optional<int64_t> device_id) const {
  Filter f;
  if (device_id) f.Add("device_id = ?", *device_id);
  Statement s = impl_->db->Prepare("SELECT count(*) FROM glove_samples" + f.sql);
  f.BindTo(s);
  s.Step();
  return s.Int(0);
}

int64_t SessionReader::CountTrackerSamples(std::optional<int64_t> device_id,
                                           std::optional<int> station) const {
  Filter f;
  if (device_id) f.Add("device_id = ?", *device_id);
  if (station) f.Add("station = ?", *station);
  Statement s = impl_->db->Prepare("SELECT count(*) FROM tracker_samples" + f.sql);
  f.BindTo(s);
  s.Step();
  return s.Int(0);
}

std::pair<int64_t, int64_t> SessionReader::TimeSpan() const {
  Statement s = impl_->db->Prepare(
      "SELECT min(lo), max(hi) FROM ("
      " SELECT min(t_ns) AS lo, max(t_ns) AS hi FROM glove_samples UNION ALL"
      " SELECT min(t_ns), max(t_ns) FROM tracker_samples UNION ALL"
      " SELECT min(t_ns), max(t_ns) FROM events UNION ALL"
      " SELECT min(t_ns), max(t_ns) FROM object_poses)");
  s.Step();
  if (s.IsNull(0)) return {0, 0};
  return {s.Int(0), s.Int(1)};
}

void SessionReader::ForEachGloveSample(const std::function<void(const GloveSample&)>& fn,
                                       TimeRange range, std::optional<int64_t> device_id) const {
  Filter f;
  f.Range("t_ns", range);
  if (device_id) f.Add("device_id = ?", *device_id);
  Statement s = impl_->db->Prepare("SELECT device_id, t_ns, raw, angles FROM glove_samples" +
                                   f.sql + " ORDER BY t_ns, rowid");
  f.BindTo(s);
  GloveSample g;
  while (s.Step()) {
    g.device_id = s.Int(0);
    g.t_ns = s.Int(1);
    g.raw = s.Blob(2);
    g.angles_rad = UnpackDoubles(s.Blob(3), 0, impl_->path, "glove angles");
    fn(g);
  }
}

void SessionReader::ForEachTrackerSample(const std::function<void(const TrackerSample&)>& fn,
                                         TimeRange range, std::optional<int64_t> device_id,
                                         std::optional<int> station) const {
  Filter f;
  f.Range("t_ns", range);
  if (device_id) f.Add("device_id = ?", *device_id);
  if (station) f.Add("station = ?", *station);
  Statement s = impl_->db->Prepare(
      "SELECT device_id, station, t_ns, x, y, z, qw, qx, qy, qz FROM tracker_samples" + f.sql +
      " ORDER BY t_ns, rowid");
  f.BindTo(s);
  TrackerSample t;
  while (s.Step()) {
    t.device_id = s.Int(0);
    t.station = static_cast<int>(s.Int(1));
    t.t_ns = s.Int(2);
    // SQLite stores a NaN as NULL: read it back as NaN so that validation sees it.
    auto real = [&s](int col) {
      return s.IsNull(col) ? std::numeric_limits<double>::quiet_NaN() : s.Real(col);
    };
    t.position_m = Eigen::Vector3d(real(3), real(4), real(5));
    t.orientation = Eigen::Quaterniond(real(6), real(7), real(8), real(9));
    fn(t);
  }
}

void SessionReader::ForEachObjectPose(const std::function<void(const ObjectPose&)>& fn,
                                      TimeRange range, const std::string& object) const {
  Filter f;
  f.Range("t_ns", range);
  std::string sql = "SELECT t_ns, object, pose FROM object_poses" + f.sql;
  if (!object.empty()) sql += f.sql.empty() ? " WHERE object = ?" : " AND object = ?";
  Statement s = impl_->db->Prepare(sql + " ORDER BY t_ns, rowid");
  f.BindTo(s);
  if (!object.empty()) s.Bind(static_cast<int>(f.args.size()) + 1, object);
  while (s.Step()) {
    fn({s.Int(0), s.Text(1), UnpackPose(s.Blob(2), impl_->path, "object pose")});
  }
}

void SessionReader::ForEachContact(const std::function<void(const Contact&)>& fn,
                                   TimeRange range) const {
  Filter f;
  f.Range("t_ns", range);
  Statement s = impl_->db->Prepare("SELECT t_ns, object, hand_part, point, normal FROM contacts" +
                                   f.sql + " ORDER BY t_ns, rowid");
  f.BindTo(s);
  while (s.Step()) {
    fn({s.Int(0), s.Text(1), s.Text(2), UnpackVec3(s.Blob(3), impl_->path, "contact point"),
        UnpackVec3(s.Blob(4), impl_->path, "contact normal")});
  }
}

std::vector<TrackerSample> SessionReader::TrackerSamples(TimeRange range,
                                                         std::optional<int64_t> device_id,
                                                         std::optional<int> station) const {
  std::vector<TrackerSample> out;
  ForEachTrackerSample([&](const TrackerSample& t) { out.push_back(t); }, range, device_id,
                       station);
  return out;
}

std::vector<GloveSample> SessionReader::GloveSamples(TimeRange range,
                                                     std::optional<int64_t> device_id) const {
  std::vector<GloveSample> out;
  ForEachGloveSample([&](const GloveSample& g) { out.push_back(g); }, range, device_id);
  return out;
}

std::vector<ObjectPose> SessionReader::ObjectPoses(TimeRange range,
                                                   const std::string& object) const {
  std::vector<ObjectPose> out;
  ForEachObjectPose([&](const ObjectPose& p) { out.push_back(p); }, range, object);
  return out;
}

std::vector<Contact> SessionReader::Contacts(TimeRange range) const {
  std::vector<Contact> out;
  ForEachContact([&](const Contact& c) { out.push_back(c); }, range);
  return out;
}

std::optional<Eigen::Isometry3d> SessionReader::Transform(const std::string& parent,
                                                          const std::string& child) const {
  if (parent == child) return Eigen::Isometry3d::Identity();
  // Breadth-first search over the frame tree; edges usable in both directions.
  const auto frames = Frames();
  std::map<std::string, Eigen::Isometry3d> parent_from;  // parent_from[f] = parent_from_f
  parent_from[parent] = Eigen::Isometry3d::Identity();
  std::deque<std::string> queue{parent};
  while (!queue.empty()) {
    const std::string at = queue.front();
    queue.pop_front();
    for (const auto& f : frames) {
      std::string next;
      Eigen::Isometry3d at_from_next;
      if (f.parent == at) {
        next = f.name;
        at_from_next = f.parent_from_name;
      } else if (f.name == at) {
        next = f.parent;
        at_from_next = f.parent_from_name.inverse();
      } else {
        continue;
      }
      if (parent_from.count(next)) continue;
      parent_from[next] = parent_from[at] * at_from_next;
      if (next == child) return parent_from[next];
      queue.push_back(next);
    }
  }
  return std::nullopt;
}

void CopySession(const std::string& from, const std::string& to, bool overwrite) {
  SessionReader check(from);  // refuses non-sessions and newer schemas
  if (fs::exists(to) && !overwrite) Fail("{}: already exists (use --overwrite to replace it)", to);
  AtomicPath out(to);
  {
    Database src(from, Database::Mode::kReadOnly);
    Database dst(out.temp_path(), Database::Mode::kCreate);
    sqlite3_backup* b = sqlite3_backup_init(dst.handle(), "main", src.handle(), "main");
    if (!b) internal::ThrowSqlite(dst.handle(), sqlite3_errcode(dst.handle()), to, "copying");
    const int rc = sqlite3_backup_step(b, -1);
    sqlite3_backup_finish(b);
    if (rc != SQLITE_DONE) internal::ThrowSqlite(dst.handle(), rc, to, "copying the session");
    dst.Exec("PRAGMA journal_mode=DELETE;");
  }
  out.Commit();
}

}  // namespace pbdvr::session
