#include "pbdvr/session/demos.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/csv_view.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/core/progress.h"

namespace pbdvr::session {
namespace {

int64_t SecondsToNs(double t) { return std::llround(t * 1e9); }

// The demo id and start time recorded by WriteDemonstrationsSession, so export restores them.
void ReadGraspData(const std::string& data_json, Demonstration& d, double& t0_s) {
  try {
    const auto j = nlohmann::json::parse(data_json);
    if (j.contains("demo") && j["demo"].is_number_integer()) d.index = j["demo"].get<int>();
    if (j.contains("t0_s") && j["t0_s"].is_number()) t0_s = j["t0_s"].get<double>();
  } catch (const nlohmann::json::exception&) {
    // Free-form event data from other tools: nothing to restore.
  }
}

}  // namespace

std::vector<Demonstration> ExtractDemonstrations(const SessionReader& session, int station) {
  const auto events = session.Events();
  std::map<std::string, ObjectInfo> objects;
  for (const auto& o : session.Objects()) objects[o.name] = o;
  const Eigen::Isometry3d world_from_transmitter =
      session.Transform("world", "transmitter").value_or(Eigen::Isometry3d::Identity());

  std::vector<Demonstration> demos;
  int ordinal = 0;
  bool any_grasp = false;
  for (size_t i = 0; i < events.size(); ++i) {
    if (events[i].kind != "grasp") continue;
    any_grasp = true;
    const Event& grasp = events[i];
    if (!objects.count(grasp.object)) {
      Fail("{}: grasp event at t={:.3f} s names unknown object '{}'", session.path(),
           grasp.t_ns * 1e-9, grasp.object);
    }
    const Event* release = nullptr;
    for (size_t k = i + 1; k < events.size(); ++k) {
      if (events[k].object == grasp.object && events[k].kind == "release") {
        release = &events[k];
        break;
      }
      if (events[k].object == grasp.object && events[k].kind == "grasp") break;
    }
    if (!release) {
      Warn(fmt::format("{}: grasp of '{}' at t={:.3f} s has no release: skipped", session.path(),
                       grasp.object, grasp.t_ns * 1e-9));
      continue;
    }
    Demonstration d;
    d.source = session.path();
    d.index = ordinal++;
    d.object = grasp.object;
    double t0_s = 0.0;
    ReadGraspData(grasp.data_json, d, t0_s);
    const TimeRange range{grasp.t_ns, release->t_ns + 1};
    session.ForEachObjectPose(
        [&](const ObjectPose& p) {
          d.t_s.push_back(t0_s + (p.t_ns - grasp.t_ns) * 1e-9);
          d.position_m.push_back(p.world_from_object.translation());
        },
        range, grasp.object);
    if (d.position_m.empty()) {
      // No recorded object poses: carry the object with the hand receiver (eq. 2.3).
      Eigen::Isometry3d world_from_object = objects[grasp.object].initial_pose;
      for (const auto& p :
           session.ObjectPoses({std::numeric_limits<int64_t>::min(), grasp.t_ns}, grasp.object)) {
        world_from_object = p.world_from_object;
      }
      const auto samples = session.TrackerSamples(range, std::nullopt, station);
      if (samples.empty()) {
        Fail("{}: no tracker samples (station {}) between grasp and release of '{}' at t={:.3f} s",
             session.path(), station, grasp.object, grasp.t_ns * 1e-9);
      }
      const Eigen::Isometry3d receiver_from_object =
          (world_from_transmitter * samples.front().transmitter_from_receiver()).inverse() *
          world_from_object;
      for (const auto& s : samples) {
        d.t_s.push_back(t0_s + (s.t_ns - grasp.t_ns) * 1e-9);
        d.position_m.push_back(
            (world_from_transmitter * s.transmitter_from_receiver() * receiver_from_object)
                .translation());
      }
    }
    demos.push_back(std::move(d));
  }
  if (!any_grasp) Fail("{}: no grasp events: no demonstrations to extract", session.path());
  if (demos.empty()) Fail("{}: no complete grasp/release pair", session.path());
  return demos;
}

std::string DemoCsvOptions::Check() const {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) {
    return fmt::format("rate must be a positive number of Hz, got {}", rate_hz);
  }
  return input.Check();
}

namespace {

// The reference reader: the whole text checked first, then the rows in order, each error
// named at the first row that has it (ReadCsv's order).
std::vector<Demonstration> ReadDemosSerial(const std::string& text, const std::string& path,
                                           const DemoCsvOptions& options, bool& times_assumed) {
  CsvTable t = CheckCsv(text, path);  // header and lines (the column map renames the header)
  ApplyColumnMap(t, options.input);
  const int c_demo = t.RequireColumn("demo");
  const int c_x = t.RequireColumn("x");
  const int c_y = t.RequireColumn("y");
  const int c_z = options.planar ? -1 : t.Column("z");
  if (options.planar && t.Column("z") >= 0) {
    Fail("{}: has a z column but planar (x,y only) input was asked for: drop --planar", path);
  }
  if (!options.planar && c_z < 0) {
    Fail("{}: missing column 'z' (header has: {}); for planar x,y data pass --planar (z = 0)", path,
         fmt::join(t.header, ","));
  }
  const int c_t = t.Column("t");
  times_assumed = c_t < 0;
  if (t.lines.empty()) Fail("{}: no samples (header only)", path);
  std::map<int64_t, size_t> slot;
  std::vector<Demonstration> demos;
  int64_t last_id = -1;  // rows come grouped by demo: the map is searched once per group
  size_t last_slot = 0;
  ForEachCsvRow(text, path, [&](size_t r, const std::vector<std::string_view>& f) {
    auto number = [&](int c) { return CsvNumber(t, f[static_cast<size_t>(c)], r, c); };
    const int64_t id = CsvInteger(t, f[static_cast<size_t>(c_demo)], r, c_demo);
    if (id < 0 || id > 1'000'000'000) t.FailAt(r, c_demo, "demo id must be 0..1e9");
    if (id != last_id) {
      auto it = slot.find(id);
      if (it == slot.end()) {
        it = slot.emplace(id, demos.size()).first;
        Demonstration d;
        d.source = path;
        d.index = static_cast<int>(id);
        // Demos of one file tend to have similar lengths: room for the previous one's samples
        // spares most of the regrowth (1,500 demos x 200 samples grew by doubling).
        const size_t expect = demos.empty() ? 0 : demos[last_slot].t_s.size();
        d.t_s.reserve(expect);
        d.position_m.reserve(expect);
        demos.push_back(std::move(d));
      }
      last_id = id;
      last_slot = it->second;
    }
    Demonstration& d = demos[last_slot];
    const double time =
        c_t >= 0 ? number(c_t) : static_cast<double>(d.t_s.size()) / options.rate_hz;
    if (!d.t_s.empty() && time <= d.t_s.back()) {
      t.FailAt(r, c_t,
               fmt::format("time {} does not increase (previous sample of demo {} at {}): "
                           "unsorted or duplicate time stamps",
                           time, id, d.t_s.back()));
    }
    d.t_s.push_back(time);
    d.position_m.push_back(ToMetres(
        Eigen::Vector3d(number(c_x), number(c_y), c_z >= 0 ? number(c_z) : 0.0), options.input));
  });
  return demos;
}

// CsvNumber's and CsvInteger's tests without a message: false for what they would refuse.
bool PlainNumber(std::string_view s, double& v) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(v);
}
bool PlainInteger(std::string_view s, int64_t& v) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && ec == std::errc() && ptr == s.data() + s.size();
}

// ReadDemosSerial's result for a text with no problem, the numbers parsed on every core
// (ForEachCsvRowInParts) and the rows then grouped in file order. False at the first thing
// the serial reader would report (any error, in whichever part): it then reads the text again
// and names the first one in file order.
bool ReadDemosInParts(const std::string& text, const std::string& path,
                      const DemoCsvOptions& options, std::vector<Demonstration>& demos,
                      bool& times_assumed) {
  int c_demo = -1, c_x = -1, c_y = -1, c_z = -1, c_t = -1;
  CsvTable t;
  try {
    t = CsvHeader(text, path);
    ApplyColumnMap(t, options.input);
    c_demo = t.RequireColumn("demo");
    c_x = t.RequireColumn("x");
    c_y = t.RequireColumn("y");
    c_z = t.Column("z");
    c_t = t.Column("t");
  } catch (const Error&) {
    return false;
  }
  if (options.planar ? c_z >= 0 : c_z < 0) return false;
  times_assumed = c_t < 0;
  // Each part's rows as runs of one demo id (a demo's samples, or the part of them that lies
  // in this part of the file), in metres; then the runs joined in file order.
  const size_t parts = static_cast<size_t>(DefaultThreads());
  std::vector<std::vector<Demonstration>> runs(parts);
  const bool plain = ForEachCsvRowInParts(
      text, t, parts, [&](size_t part, const std::vector<std::string_view>& f) {
        int64_t id = 0;
        double time = 0.0, x = 0.0, y = 0.0, z = 0.0;
        auto number = [&](int c, double& v) { return PlainNumber(f[static_cast<size_t>(c)], v); };
        if (!PlainInteger(f[static_cast<size_t>(c_demo)], id) || id < 0 || id > 1'000'000'000) {
          return false;
        }
        if (c_t >= 0 && !number(c_t, time)) return false;
        if (!number(c_x, x) || !number(c_y, y) || (c_z >= 0 && !number(c_z, z))) return false;
        std::vector<Demonstration>& mine = runs[part];
        if (mine.empty() || mine.back().index != id) {
          const size_t expect = mine.empty() ? 0 : mine.back().t_s.size();
          mine.emplace_back().index = static_cast<int>(id);
          mine.back().t_s.reserve(expect);
          mine.back().position_m.reserve(expect);
        }
        Demonstration& d = mine.back();
        // Without a t column the time is the sample's place in its demo: set again below
        // for a run that continues an earlier one.
        if (c_t < 0) time = static_cast<double>(d.t_s.size()) / options.rate_hz;
        if (!d.t_s.empty() && time <= d.t_s.back()) return false;
        d.t_s.push_back(time);
        d.position_m.push_back(ToMetres(Eigen::Vector3d(x, y, z), options.input));
        return true;
      });
  if (!plain) return false;
  demos.clear();
  std::map<int64_t, size_t> slot;
  for (auto& part : runs) {
    for (Demonstration& run : part) {
      const auto [it, fresh] = slot.emplace(run.index, demos.size());
      if (fresh) {
        run.source = path;
        demos.push_back(std::move(run));
        continue;
      }
      Demonstration& d = demos[it->second];
      if (c_t < 0) {
        for (size_t k = 0; k < run.t_s.size(); ++k) {
          run.t_s[k] = static_cast<double>(d.t_s.size() + k) / options.rate_hz;
        }
      }
      if (run.t_s.front() <= d.t_s.back()) return false;
      d.t_s.insert(d.t_s.end(), run.t_s.begin(), run.t_s.end());
      d.position_m.insert(d.position_m.end(), run.position_m.begin(), run.position_m.end());
    }
  }
  return !demos.empty();
}

}  // namespace

std::vector<Demonstration> ReadDemonstrationsCsv(const std::string& path,
                                                 const DemoCsvOptions& options) {
  if (std::string why = options.Check(); !why.empty()) throw Error(why);
  std::vector<Demonstration> demos;
  bool times_assumed = false;
  {
    // Fields as views into the text, one row at a time: a string per field cost ten times the
    // parse itself. The text is freed before the check, which reuses its pages.
    const std::string text = ReadRegularFile(path, "a CSV file");
    if (!ReadDemosInParts(text, path, options, demos, times_assumed)) {
      demos = ReadDemosSerial(text, path, options, times_assumed);
    }
  }
  CheckPlausibleDemonstrations(demos, path, options.input, times_assumed, false);
  return demos;
}

void CheckPlausibleDemonstrations(const std::vector<Demonstration>& demos,
                                  const std::string& source, const PositionInputOptions& options,
                                  bool times_assumed, bool from_session) {
  if (!options.plausibility_check) return;
  std::vector<std::string> names;
  names.reserve(demos.size());
  for (const auto& d : demos) names.push_back(fmt::format("demo {}", d.index));
  std::vector<PositionTrack> tracks;
  for (size_t i = 0; i < demos.size(); ++i) {
    tracks.push_back({names[i], &demos[i].t_s, &demos[i].position_m});
  }
  CheckPlausiblePositions(tracks, source, options, times_assumed, from_session);
}

void WriteDemonstrationsCsv(const std::string& path, const std::vector<Demonstration>& demos,
                            const std::vector<std::string>& label_names) {
  std::set<int> ids;
  for (const auto& d : demos) ids.insert(d.index);
  const bool renumber = ids.size() != demos.size();
  AtomicFile f(path);
  CsvWriter w(f.stream());
  std::vector<std::string> header = {"demo", "t", "x", "y", "z"};
  if (renumber) header.push_back("source");
  header.insert(header.end(), label_names.begin(), label_names.end());
  w.Row(header);
  for (size_t k = 0; k < demos.size(); ++k) {
    const Demonstration& d = demos[k];
    for (size_t i = 0; i < d.position_m.size(); ++i) {
      w << (renumber ? static_cast<int>(k) : d.index) << (i < d.t_s.size() ? d.t_s[i] : 0.0)
        << d.position_m[i].x() << d.position_m[i].y() << d.position_m[i].z();
      if (renumber) w << d.source;
      for (const auto& name : label_names) w << InputList::Label(d.labels, name);
      w.End();
    }
  }
  f.Commit();
}

bool IsSessionFile(const std::string& path) {
  // Never open a FIFO or device to peek at it (that can block): the reader refuses it later.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  char header[16] = {};
  in.read(header, 16);
  return in.gcount() == 16 && std::string(header, 15) == "SQLite format 3";
}

std::string CheckDemonstrationInputs(const std::vector<std::string>& inputs) {
  return inputs.empty() ? "no input given (sessions or demonstrations CSV)" : "";
}

std::vector<Demonstration> LoadDemonstrations(const std::vector<std::string>& inputs,
                                              const DemoCsvOptions& options) {
  if (std::string why = CheckDemonstrationInputs(inputs); !why.empty()) throw Error(why);
  InputList list;
  for (const auto& in : inputs) list.inputs.push_back({in, {}});
  return LoadDemonstrations(list, options);
}

std::vector<Demonstration> LoadDemonstrations(const InputList& inputs,
                                              const DemoCsvOptions& options) {
  if (inputs.inputs.empty()) throw Error(CheckDemonstrationInputs({}));
  std::vector<Demonstration> all;
  for (const auto& in : inputs.inputs) {
    RequireRegularFile(in.path, "a session or demonstrations CSV file");
    std::vector<Demonstration> some;
    if (IsSessionFile(in.path)) {
      some = ExtractDemonstrations(SessionReader(in.path));
      CheckPlausibleDemonstrations(some, in.path, options.input, false, true);
    } else {
      some = ReadDemonstrationsCsv(in.path, options);
    }
    for (auto& d : some) {
      d.labels = in.labels;
      all.push_back(std::move(d));
    }
  }
  return all;
}

void WriteDemonstrationsSession(const std::string& path, const std::vector<Demonstration>& demos,
                                bool overwrite) {
  if (demos.empty()) Fail("{}: no demonstrations to write", path);
  WriterOptions options;
  options.overwrite = overwrite;
  auto w = SessionWriter::Create(path, options);
  // Rate as measured from the first demo with times (informational).
  double rate = 0.0;
  for (const auto& d : demos) {
    if (d.t_s.size() > 1) {
      rate = static_cast<double>(d.t_s.size() - 1) / (d.t_s.back() - d.t_s.front());
      break;
    }
  }
  DeviceInfo tracker{0,          "tracker",
                     "imported", "import:" + demos.front().source,
                     rate,       R"({"stations":1,"note":"receiver carries the object centre"})"};
  const int64_t dev = w->AddDevice(tracker);
  w->SetMeta("rig", "imported demonstrations CSV");
  w->SetMeta("source", demos.front().source);
  w->AddFrame({"transmitter", "world", Eigen::Isometry3d::Identity()});
  ObjectInfo object;
  object.name = "object";
  object.role = "graspable";
  object.shape = "box";
  object.size_json = R"({"x":0.05,"y":0.05,"z":0.05})";
  object.initial_pose.translation() = demos.front().position_m.front();
  w->AddObject(object);
  int64_t offset_ns = 0;
  for (const auto& d : demos) {
    if (d.position_m.empty()) continue;
    const double t0 = d.t_s.empty() ? 0.0 : d.t_s.front();
    const int64_t start = offset_ns;
    w->AddEvent(
        {start, "grasp", object.name, nlohmann::json{{"demo", d.index}, {"t0_s", t0}}.dump()});
    int64_t last = start;
    for (size_t i = 0; i < d.position_m.size(); ++i) {
      const double t = i < d.t_s.size() ? d.t_s[i] - t0 : static_cast<double>(i) * 0.01;
      last = start + SecondsToNs(t);
      TrackerSample s;
      s.device_id = dev;
      s.station = 1;
      s.t_ns = last;
      s.position_m = d.position_m[i];
      w->AddTrackerSample(s);
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = d.position_m[i];
      w->AddObjectPose({last, object.name, pose});
    }
    w->AddEvent({last, "release", object.name, nlohmann::json{{"demo", d.index}}.dump()});
    offset_ns = last + 1'000'000'000;
    // The pause between demonstrations is not missing data: record it as an explained gap.
    if (&d != &demos.back()) w->AddGap({dev, last, offset_ns, "between demonstrations"});
  }
  w->Close();
}

}  // namespace pbdvr::session
