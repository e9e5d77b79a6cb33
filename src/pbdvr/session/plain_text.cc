#include "pbdvr/session/plain_text.h"

#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/session.h"

namespace pbdvr::session {
namespace {

int64_t ToNs(const CsvTable& t, size_t r, int c) {
  const double s = t.Number(r, c);
  if (std::abs(s) > 9e9) t.FailAt(r, c, "time out of range (more than 9e9 s)");
  return std::llround(s * 1e9);
}

// Times must increase strictly within each stream; the key names the stream.
template <class Key>
void CheckIncreasing(std::map<Key, int64_t>& last, const Key& key, int64_t t, const CsvTable& tab,
                     size_t r, int c) {
  auto it = last.find(key);
  if (it != last.end() && t <= it->second) {
    tab.FailAt(r, c, "time does not increase within its stream (unsorted or duplicate)");
  }
  last[key] = t;
}

struct Track {
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> position_m;
};

void CheckTrackerStreams(const std::map<std::pair<int64_t, int64_t>, Track>& streams,
                         const std::string& source, const PositionInputOptions& options) {
  std::vector<std::string> names;
  for (const auto& [key, track] : streams) {
    names.push_back(fmt::format("device {} station {}", key.first, key.second));
  }
  std::vector<PositionTrack> tracks;
  size_t i = 0;
  for (const auto& [key, track] : streams) {
    tracks.push_back({names[i++], &track.t_s, &track.position_m});
  }
  CheckPlausiblePositions(tracks, source, options, false);
}

}  // namespace

PlainTextKind ParsePlainTextKind(const std::string& name) {
  if (name == "demos") return PlainTextKind::kDemos;
  if (name == "tracker") return PlainTextKind::kTracker;
  if (name == "glove") return PlainTextKind::kGlove;
  if (name == "events") return PlainTextKind::kEvents;
  throw Error(CheckPlainTextKind(name));
}

std::string CheckPlainTextKind(const std::string& name) {
  if (name == "demos" || name == "tracker" || name == "glove" || name == "events") return {};
  return "--what must be demos, tracker, glove or events, not '" + name + "'";
}

size_t ExportCsv(const std::string& session_path, PlainTextKind kind, const std::string& out) {
  const SessionReader s(session_path);
  if (kind == PlainTextKind::kDemos) {
    const auto demos = ExtractDemonstrations(s);
    WriteDemonstrationsCsv(out, demos);
    size_t n = 0;
    for (const auto& d : demos) n += d.position_m.size();
    return n;
  }
  AtomicFile f(out);
  CsvWriter w(f.stream());
  size_t rows = 0;
  if (kind == PlainTextKind::kTracker) {
    w.Row({"device_id", "station", "t", "x", "y", "z", "qw", "qx", "qy", "qz"});
    s.ForEachTrackerSample([&](const TrackerSample& t) {
      if (!t.position_m.allFinite() || !t.orientation.coeffs().allFinite()) {
        Fail("{}: non-finite tracker sample at t={} s (run pbdvr validate)", session_path,
             t.t_ns * 1e-9);
      }
      w << t.device_id << t.station << t.t_ns * 1e-9 << t.position_m.x() << t.position_m.y()
        << t.position_m.z() << t.orientation.w() << t.orientation.x() << t.orientation.y()
        << t.orientation.z();
      w.End();
      ++rows;
    });
  } else if (kind == PlainTextKind::kGlove) {
    size_t width = 0;
    s.ForEachGloveSample([&](const GloveSample& g) {
      if (rows == 0) {
        width = g.angles_rad.size();
        std::vector<std::string> header{"device_id", "t"};
        for (size_t i = 0; i < width; ++i) header.push_back(fmt::format("a{}", i));
        w.Row(header);
      }
      if (g.angles_rad.size() != width) {
        Fail("{}: glove samples with {} and {} angles cannot share one CSV", session_path, width,
             g.angles_rad.size());
      }
      w << g.device_id << g.t_ns * 1e-9;
      for (double a : g.angles_rad) {
        if (!std::isfinite(a)) {
          Fail("{}: non-finite glove angle at t={} s", session_path, g.t_ns * 1e-9);
        }
        w << a;
      }
      w.End();
      ++rows;
    });
    if (rows == 0) w.Row({"device_id", "t"});
  } else {
    w.Row({"t", "kind", "object", "data_json"});
    for (const auto& e : s.Events()) {
      w << e.t_ns * 1e-9 << e.kind << e.object << e.data_json;
      w.End();
      ++rows;
    }
  }
  f.Commit();
  return rows;
}

std::string CheckImportCsv(const std::vector<std::string>& files, const ImportOptions& options) {
  if (files.empty()) return "import: no CSV file given";
  return options.input.Check();
}

void ImportCsv(const std::vector<std::string>& files, const std::string& session_path,
               const ImportOptions& options) {
  if (std::string why = CheckImportCsv(files, options); !why.empty()) throw Error(why);
  std::vector<CsvTable> tables;
  bool demos = false, other = false;
  std::set<std::string> mapped;
  for (const auto& f : files) {
    if (IsSessionFile(f)) Fail("{}: is a session file, not a CSV (use it directly)", f);
    tables.push_back(ReadCsv(f));
    for (const auto& k : ApplyColumnMap(tables.back(), options.input, false)) mapped.insert(k);
    const CsvTable& t = tables.back();
    const bool is_demos = t.Column("demo") >= 0;
    demos |= is_demos;
    other |= !is_demos;
    if (t.num_rows() == 0) Fail("{}: no rows (header only)", f);
  }
  for (const auto& [ours, theirs] : ParseColumnMap(options.input.columns)) {
    if (!mapped.count(ours)) {
      Fail("{}: --columns maps {}={} but no file has a column '{}'", files.front(), ours, theirs,
           theirs);
    }
  }
  if (demos) {
    if (other || files.size() > 1) {
      throw Error("import: give demonstrations CSV alone (one file)");
    }
    DemoCsvOptions o;
    o.rate_hz = options.rate_hz;
    o.planar = options.planar;
    o.input = options.input;
    WriteDemonstrationsSession(session_path, ReadDemonstrationsCsv(files[0], o), options.overwrite);
    return;
  }
  WriterOptions wo;
  wo.overwrite = options.overwrite;
  auto w = SessionWriter::Create(session_path, wo);
  w->SetMeta("rig", "imported CSV");
  std::set<std::string> objects;
  std::map<std::pair<std::string, int64_t>, int64_t> device_ids;  // (kind, csv id) -> session id
  auto device = [&](const std::string& kind, int64_t csv_id) {
    auto key = std::make_pair(kind, csv_id);
    auto it = device_ids.find(key);
    if (it != device_ids.end()) return it->second;
    DeviceInfo d;
    d.kind = kind;
    d.model = "imported";
    d.port = "import";
    const int64_t id = w->AddDevice(d);
    device_ids[key] = id;
    return id;
  };
  for (const CsvTable& t : tables) {
    if (t.Column("station") >= 0 || t.Column("qw") >= 0) {
      t.RequireColumns({"device_id", "station", "t", "x", "y", "z", "qw", "qx", "qy", "qz"});
      std::map<std::pair<int64_t, int64_t>, int64_t> last;
      std::map<std::pair<int64_t, int64_t>, Track> streams;  // for the plausibility check
      const int c_t = t.Column("t");
      for (size_t r = 0; r < t.num_rows(); ++r) {
        TrackerSample s;
        const int64_t dev = t.Integer(r, t.Column("device_id"));
        s.station = static_cast<int>(t.Integer(r, t.Column("station")));
        if (s.station < 1 || s.station > 8)
          t.FailAt(r, t.Column("station"), "station must be 1..8");
        s.device_id = device("tracker", dev);
        s.t_ns = ToNs(t, r, c_t);
        CheckIncreasing(last, std::make_pair(dev, static_cast<int64_t>(s.station)), s.t_ns, t, r,
                        c_t);
        s.position_m =
            ToMetres(Eigen::Vector3d(t.Number(r, t.Column("x")), t.Number(r, t.Column("y")),
                                     t.Number(r, t.Column("z"))),
                     options.input);
        Track& track = streams[{dev, s.station}];
        track.t_s.push_back(s.t_ns * 1e-9);
        track.position_m.push_back(s.position_m);
        s.orientation =
            Eigen::Quaterniond(t.Number(r, t.Column("qw")), t.Number(r, t.Column("qx")),
                               t.Number(r, t.Column("qy")), t.Number(r, t.Column("qz")));
        if (std::abs(s.orientation.norm() - 1.0) > 1e-3) {
          t.FailAt(r, t.Column("qw"),
                   fmt::format("quaternion norm {:.6f}, expected 1", s.orientation.norm()));
        }
        w->AddTrackerSample(s);
      }
      CheckTrackerStreams(streams, t.source, options.input);
    } else if (t.Column("a0") >= 0) {
      t.RequireColumns({"device_id", "t"});
      std::vector<int> angle_cols;
      for (int i = 0; t.Column(fmt::format("a{}", i)) >= 0; ++i) {
        angle_cols.push_back(t.Column(fmt::format("a{}", i)));
      }
      std::map<int64_t, int64_t> last;
      const int c_t = t.Column("t");
      for (size_t r = 0; r < t.num_rows(); ++r) {
        GloveSample g;
        const int64_t dev = t.Integer(r, t.Column("device_id"));
        g.device_id = device("glove", dev);
        g.t_ns = ToNs(t, r, c_t);
        CheckIncreasing(last, dev, g.t_ns, t, r, c_t);
        for (int c : angle_cols) g.angles_rad.push_back(t.Number(r, c));
        w->AddGloveSample(g);
      }
    } else if (t.Column("kind") >= 0) {
      t.RequireColumns({"t", "kind", "object"});
      const int c_data = t.Column("data_json");
      int64_t prev = std::numeric_limits<int64_t>::min();
      for (size_t r = 0; r < t.num_rows(); ++r) {
        Event e;
        e.t_ns = ToNs(t, r, t.Column("t"));
        if (e.t_ns < prev) t.FailAt(r, t.Column("t"), "events are not in time order");
        prev = e.t_ns;
        e.kind = t.Text(r, t.Column("kind"));
        if (e.kind.empty()) t.FailAt(r, t.Column("kind"), "empty event kind");
        e.object = t.Text(r, t.Column("object"));
        e.data_json = c_data >= 0 && !t.Text(r, c_data).empty() ? t.Text(r, c_data) : "{}";
        if (!e.object.empty() && !objects.count(e.object)) {
          // Events name objects a CSV cannot describe: register them with an unknown shape.
          ObjectInfo o;
          o.name = e.object;
          o.role = "graspable";
          o.shape = "unknown";
          w->AddObject(o);
          objects.insert(e.object);
        }
        w->AddEvent(e);
      }
    } else {
      std::string have;
      for (const auto& h : t.header) have += (have.empty() ? "" : ",") + h;
      Fail(
          "{}: unrecognised CSV (header: {}); expected demos (demo,t,x,y,z), tracker "
          "(device_id,station,t,x,y,z,qw,qx,qy,qz), glove (device_id,t,a0,...) or events "
          "(t,kind,object,data_json)",
          t.source, have);
    }
  }
  w->Close();
}

}  // namespace pbdvr::session
