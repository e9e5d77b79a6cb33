#include "pbdvr/session/inspect.h"

#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/session/sqlite_db.h"

namespace pbdvr::session {
namespace {

std::string Seconds(int64_t ns) { return fmt::format("{:.3f} s", ns * 1e-9); }

// Per stream (device, station) time statistics gathered in one pass.
struct Stream {
  int64_t count = 0, first = 0, last = 0, prev = 0;
  int64_t gaps = 0, non_finite = 0, bad_quaternion = 0;
  std::vector<std::string> reports;
};

void Report(Stream& s, int max_reports, std::string line) {
  if (static_cast<int>(s.reports.size()) < max_reports) s.reports.push_back(std::move(line));
}

// Recorded gaps (the capture's watchdog wrote them) explain a pause in that device's stream.
using GapList = std::vector<std::pair<int64_t, int64_t>>;
bool Explained(const GapList* gaps, int64_t from, int64_t to) {
  if (!gaps) return false;
  for (const auto& [a, b] : *gaps) {
    if (a <= to && b >= from) return true;
  }
  return false;
}

void CheckTime(Stream& s, int64_t t, const std::string& name, const ValidateOptions& o,
               const GapList* recorded = nullptr) {
  if (s.count == 0) {
    s.first = t;
  } else if ((t - s.prev) * 1e-9 > o.max_gap_s && !Explained(recorded, s.prev, t)) {
    ++s.gaps;
    Report(s, o.max_reports,
           fmt::format("{}: gap of {:.3f} s after t={} (threshold {} s)", name, (t - s.prev) * 1e-9,
                       Seconds(s.prev), o.max_gap_s));
  }
  s.prev = t;
  s.last = std::max(s.last, t);
  ++s.count;
}

void Flush(const Stream& s, const std::string& path, const std::string& name,
           std::vector<std::string>& problems, int max_reports) {
  for (const auto& r : s.reports) problems.push_back(path + ": " + r);
  const int64_t total = s.gaps + s.non_finite + s.bad_quaternion;
  if (total > static_cast<int64_t>(s.reports.size())) {
    problems.push_back(
        fmt::format("{}: {}: {} more problems of the same kinds ({} gaps, {} non-finite, {} "
                    "non-unit quaternions)",
                    path, name, total - static_cast<int64_t>(s.reports.size()), s.gaps,
                    s.non_finite, s.bad_quaternion));
  }
}

}  // namespace

std::string SessionSummary(const SessionReader& s) {
  const auto meta = s.Meta();
  const auto [t0, t1] = s.TimeSpan();
  std::string out = fmt::format("session    {}\n", s.path());
  out += fmt::format("schema     version {}", s.schema_version());
  if (meta.count("created_utc")) out += ", created " + meta.at("created_utc");
  out += "\n";
  for (const char* k : {"subject", "hand", "rig", "generator", "notes"}) {
    if (meta.count(k) && !meta.at(k).empty()) out += fmt::format("{:<10} {}\n", k, meta.at(k));
  }
  out +=
      fmt::format("duration   {:.3f} s ({} .. {})\n", (t1 - t0) * 1e-9, Seconds(t0), Seconds(t1));
  const auto devices = s.Devices();
  out += fmt::format("devices    {}\n", devices.size());
  for (const auto& d : devices) {
    if (d.kind == "glove") {
      int64_t n = 0, first = 0, last = 0;
      s.ForEachGloveSample(
          [&](const GloveSample& g) {
            if (n++ == 0) first = g.t_ns;
            last = g.t_ns;
          },
          {}, d.id);
      const double rate = n > 1 && last > first ? (n - 1) / ((last - first) * 1e-9) : 0.0;
      out +=
          fmt::format("  #{} glove   {} on {}: {} samples, nominal {:.1f} Hz, measured {:.1f} Hz\n",
                      d.id, d.model, d.port, n, d.rate_hz, rate);
    } else {
      std::map<int, std::array<int64_t, 3>> stations;  // count, first, last
      s.ForEachTrackerSample(
          [&](const TrackerSample& t) {
            auto& st = stations[t.station];
            if (st[0]++ == 0) st[1] = t.t_ns;
            st[2] = t.t_ns;
          },
          {}, d.id);
      out += fmt::format("  #{} {} {} on {}: nominal {:.1f} Hz\n", d.id, d.kind, d.model, d.port,
                         d.rate_hz);
      for (const auto& [station, st] : stations) {
        const double rate =
            st[0] > 1 && st[2] > st[1] ? (st[0] - 1) / ((st[2] - st[1]) * 1e-9) : 0.0;
        out +=
            fmt::format("      station {}: {} samples, measured {:.1f} Hz\n", station, st[0], rate);
      }
    }
  }
  const auto gaps = s.Gaps();
  int64_t gap_ns = 0;
  for (const auto& g : gaps) gap_ns += g.t_end_ns - g.t_start_ns;
  out += fmt::format("gaps       {} recorded, {:.3f} s in total\n", gaps.size(), gap_ns * 1e-9);
  for (size_t i = 0; i < gaps.size() && i < 5; ++i) {
    out += fmt::format("  device #{} {} .. {} ({})\n", gaps[i].device_id,
                       Seconds(gaps[i].t_start_ns), Seconds(gaps[i].t_end_ns), gaps[i].reason);
  }
  std::map<std::string, int> kinds;
  const auto events = s.Events();
  for (const auto& e : events) ++kinds[e.kind];
  out += fmt::format("events     {}", events.size());
  std::string by_kind;
  for (const auto& [k, n] : kinds)
    by_kind += fmt::format("{}{} {}", by_kind.empty() ? "" : ", ", k, n);
  out += by_kind.empty() ? "\n" : " (" + by_kind + ")\n";
  const auto objects = s.Objects();
  out += fmt::format("objects    {}\n", objects.size());
  for (const auto& o : objects) {
    const Eigen::Vector3d p = o.initial_pose.translation();
    out += fmt::format("  {} ({}, {}) at ({:.3f}, {:.3f}, {:.3f}) m\n", o.name, o.role, o.shape,
                       p.x(), p.y(), p.z());
  }
  const auto frames = s.Frames();
  if (!frames.empty()) {
    out += "frames    ";
    for (const auto& f : frames) out += " " + f.parent + "_from_" + f.name;
    out += "\n";
  }
  return out;
}

void SessionCounts::Add(const SessionCounts& o) {
  duration_s += o.duration_s;
  devices += o.devices;
  tracker_samples += o.tracker_samples;
  glove_samples += o.glove_samples;
  events += o.events;
  grasps += o.grasps;
}

SessionCounts CountSession(const SessionReader& s) {
  SessionCounts c;
  const auto [t0, t1] = s.TimeSpan();
  c.duration_s = (t1 - t0) * 1e-9;
  c.devices = static_cast<int64_t>(s.Devices().size());
  c.tracker_samples = s.CountTrackerSamples();
  c.glove_samples = s.CountGloveSamples();
  const auto events = s.Events();
  c.events = static_cast<int64_t>(events.size());
  for (const auto& e : events) c.grasps += e.kind == "grasp";
  return c;
}

std::string OneLine(const SessionCounts& c) {
  return fmt::format("{:.3f} s, {} devices, {} tracker + {} glove samples, {} events ({} grasps)",
                     c.duration_s, c.devices, c.tracker_samples, c.glove_samples, c.events,
                     c.grasps);
}

std::string ValidateOptions::Check() const {
  if (!(max_gap_s > 0)) return "max_gap_s must be positive";
  if (max_reports < 1) return "max_reports must be at least 1";
  if (!(quaternion_tolerance > 0)) return "quaternion_tolerance must be positive";
  return {};
}

void ValidateOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "max_gap_s", &max_gap_s, "sampling interval reported as a gap, seconds");
  r.Add(section, "max_reports", &max_reports, "problem lines per check and stream");
  r.Add(section, "quaternion_tolerance", &quaternion_tolerance, "allowed | |q| - 1 |");
}

std::vector<std::string> ValidateSession(const std::string& path, const ValidateOptions& o) {
  std::vector<std::string> problems;
  std::unique_ptr<SessionReader> reader;
  try {
    reader = std::make_unique<SessionReader>(path);
    // Page-level damage that the reads below might not touch.
    internal::Database db(path, internal::Database::Mode::kReadOnly);
    internal::Statement qc = db.Prepare("PRAGMA quick_check");
    while (qc.Step()) {
      if (qc.Text(0) != "ok") problems.push_back(path + ": integrity: " + qc.Text(0));
    }
  } catch (const Error& e) {
    problems.push_back(e.what());
    return problems;
  }
  const SessionReader& s = *reader;
  try {
    // Time order as recorded (row order): the readers return rows sorted by time, which would
    // hide samples written out of order.
    {
      internal::Database db(path, internal::Database::Mode::kReadOnly);
      for (const char* table : {"tracker_samples", "glove_samples"}) {
        const bool tracker = std::string(table) == "tracker_samples";
        internal::Statement q = db.Prepare(fmt::format(
            "SELECT device_id, {}, t_ns FROM {} ORDER BY rowid", tracker ? "station" : "0", table));
        std::map<std::pair<int64_t, int64_t>, std::pair<int64_t, int64_t>> last;  // t, index
        std::map<std::pair<int64_t, int64_t>, int64_t> bad;
        while (q.Step()) {
          const auto key = std::make_pair(q.Int(0), q.Int(1));
          const int64_t t = q.Int(2);
          auto it = last.find(key);
          if (it != last.end() && t <= it->second.first) {
            if (bad[key]++ < o.max_reports) {
              problems.push_back(fmt::format(
                  "{}: {} device {}{}: time not increasing at sample {} (t={} after {})", path,
                  tracker ? "tracker" : "glove", key.first,
                  tracker ? fmt::format(" station {}", key.second) : "", it->second.second,
                  Seconds(t), Seconds(it->second.first)));
            }
          }
          const int64_t index = it == last.end() ? 1 : it->second.second + 1;
          last[key] = {t, index};
        }
        for (const auto& [key, n] : bad) {
          if (n > o.max_reports) {
            problems.push_back(fmt::format("{}: {} device {}: {} more non-increasing times", path,
                                           tracker ? "tracker" : "glove", key.first,
                                           n - o.max_reports));
          }
        }
      }
    }
    std::map<int64_t, GapList> recorded;
    for (const auto& g : s.Gaps()) recorded[g.device_id].emplace_back(g.t_start_ns, g.t_end_ns);
    auto gaps_of = [&](int64_t id) { return recorded.count(id) ? &recorded[id] : nullptr; };
    std::map<int64_t, std::string> kinds;
    for (const auto& d : s.Devices()) kinds[d.id] = d.kind;
    std::map<std::pair<int64_t, int>, Stream> tracker;
    s.ForEachTrackerSample([&](const TrackerSample& t) {
      const std::string name = fmt::format("tracker device {} station {}", t.device_id, t.station);
      Stream& st = tracker[{t.device_id, t.station}];
      if (!kinds.count(t.device_id)) {
        Report(st, o.max_reports, fmt::format("{}: device not in the devices table", name));
      }
      CheckTime(st, t.t_ns, name, o, gaps_of(t.device_id));
      const Eigen::Vector4d q(t.orientation.w(), t.orientation.x(), t.orientation.y(),
                              t.orientation.z());
      if (!t.position_m.allFinite() || !q.allFinite()) {
        ++st.non_finite;
        Report(st, o.max_reports,
               fmt::format("{}: non-finite pose at t={}", name, Seconds(t.t_ns)));
      } else if (std::abs(q.norm() - 1.0) > o.quaternion_tolerance) {
        ++st.bad_quaternion;
        Report(st, o.max_reports,
               fmt::format("{}: quaternion norm {:.6f} (not unit) at t={}", name, q.norm(),
                           Seconds(t.t_ns)));
      }
    });
    for (auto& [key, st] : tracker) {
      Flush(st, path, fmt::format("tracker device {} station {}", key.first, key.second), problems,
            o.max_reports);
    }
    std::map<int64_t, Stream> glove;
    std::map<int64_t, size_t> glove_width;
    s.ForEachGloveSample([&](const GloveSample& g) {
      const std::string name = fmt::format("glove device {}", g.device_id);
      Stream& st = glove[g.device_id];
      CheckTime(st, g.t_ns, name, o, gaps_of(g.device_id));
      bool finite = !g.angles_rad.empty();
      for (double a : g.angles_rad) finite = finite && std::isfinite(a);
      if (!finite) {
        ++st.non_finite;
        Report(st, o.max_reports,
               fmt::format("{}: missing or non-finite angles at t={}", name, Seconds(g.t_ns)));
      }
      auto [it, fresh] = glove_width.emplace(g.device_id, g.angles_rad.size());
      if (!fresh && it->second != g.angles_rad.size()) {
        ++st.non_finite;
        Report(st, o.max_reports,
               fmt::format("{}: {} angles at t={}, earlier samples had {}", name,
                           g.angles_rad.size(), Seconds(g.t_ns), it->second));
      }
    });
    for (auto& [id, st] : glove)
      Flush(st, path, fmt::format("glove device {}", id), problems, o.max_reports);

    std::set<std::string> objects;
    for (const auto& ob : s.Objects()) objects.insert(ob.name);
    std::map<std::string, int64_t> held;  // object -> grasp time
    for (const auto& e : s.Events()) {
      if ((e.kind == "grasp" || e.kind == "release") && !objects.count(e.object)) {
        problems.push_back(fmt::format("{}: {} event at t={} names unknown object '{}'", path,
                                       e.kind, Seconds(e.t_ns), e.object));
        continue;
      }
      if (e.kind == "grasp") {
        if (held.count(e.object)) {
          problems.push_back(fmt::format("{}: '{}' grasped again at t={} without a release", path,
                                         e.object, Seconds(e.t_ns)));
        }
        held[e.object] = e.t_ns;
      } else if (e.kind == "release") {
        if (!held.count(e.object)) {
          problems.push_back(fmt::format("{}: release of '{}' at t={} without a grasp", path,
                                         e.object, Seconds(e.t_ns)));
        }
        held.erase(e.object);
      }
    }
    for (const auto& [obj, t] : held) {
      problems.push_back(
          fmt::format("{}: grasp of '{}' at t={} is never released", path, obj, Seconds(t)));
    }
    int bad_poses = 0;
    s.ForEachObjectPose([&](const ObjectPose& p) {
      if (!p.world_from_object.matrix().allFinite() && bad_poses++ < o.max_reports) {
        problems.push_back(
            fmt::format("{}: non-finite pose of '{}' at t={}", path, p.object, Seconds(p.t_ns)));
      }
    });
  } catch (const Error& e) {
    problems.push_back(e.what());
  }
  return problems;
}

}  // namespace pbdvr::session
