#include "pbdvr/traj/trajectory_export.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iterator>
#include <ostream>
#include <string_view>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/nurbs/curve_distances.h"
#include "pbdvr/nurbs/curve_io.h"

namespace pbdvr::traj {
namespace {

// Peak |s''| of the quintic minimum-jerk law per L / T^2: 10 / sqrt(3).
constexpr double kMinJerkPeakAccel = 5.773502691896258;
constexpr double kMinJerkPeakSpeed = 1.875;  // per L / T

struct Profile {
  double duration_s = 0.0, peak_speed = 0.0;
  double accel_time = 0.0;  // trapezoid: time spent accelerating
  bool minjerk = false;
  double length = 0.0, accel = 0.0;
  // Arc length and speed at time t.
  std::pair<double, double> At(double t) const {
    t = std::clamp(t, 0.0, duration_s);
    if (minjerk) {
      const double r = t / duration_s;
      const double s = length * r * r * r * (10.0 + r * (-15.0 + 6.0 * r));
      const double v = length / duration_s * 30.0 * r * r * (1.0 - r) * (1.0 - r);
      return {s, v};
    }
    const double ta = accel_time, tc = duration_s - 2.0 * ta;
    if (t < ta) return {0.5 * accel * t * t, accel * t};
    if (t <= ta + tc) return {0.5 * accel * ta * ta + peak_speed * (t - ta), peak_speed};
    const double tr = duration_s - t;
    return {length - 0.5 * accel * tr * tr, accel * tr};
  }
};

Profile MakeProfile(const TrajectoryExportOptions& o, double length) {
  Profile p;
  p.length = length;
  p.accel = o.max_accel_m_s2;
  if (o.profile == SpeedProfile::kMinJerk) {
    p.minjerk = true;
    p.duration_s = std::max(kMinJerkPeakSpeed * length / o.speed_m_s,
                            std::sqrt(kMinJerkPeakAccel * length / o.max_accel_m_s2));
    p.peak_speed = kMinJerkPeakSpeed * length / p.duration_s;
    return p;
  }
  const double v = o.speed_m_s, a = o.max_accel_m_s2;
  if (v * v / a >= length) {
    // Triangle: the curve is too short to reach the cruise speed.
    p.peak_speed = std::sqrt(a * length);
    p.accel_time = p.peak_speed / a;
    p.duration_s = 2.0 * p.accel_time;
  } else {
    p.peak_speed = v;
    p.accel_time = v / a;
    p.duration_s = 2.0 * p.accel_time + (length - v * v / a) / v;
  }
  return p;
}

}  // namespace

std::string TrajectoryExportOptions::Check() const {
  if (!(speed_m_s > 0.0) || !std::isfinite(speed_m_s)) return "trajectory speed must be positive";
  if (!(max_accel_m_s2 > 0.0) || !std::isfinite(max_accel_m_s2)) {
    return "trajectory acceleration limit must be positive";
  }
  if (ToString(profile).empty()) {
    return "trajectory profile must be trapezoid or minjerk";
  }
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s)) {
    return "trajectory sample period must be positive";
  }
  if (frame.empty()) return "trajectory frame name must not be empty";
  return {};
}

void TrajectoryExportOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.Add(section, "speed", &speed_m_s, "cruise speed along the path (m/s)");
  registry.Add(section, "max_accel", &max_accel_m_s2, "tangential acceleration limit (m/s^2)");
  registry.AddEnum(section, "profile", &profile, kSpeedProfileNames,
                   "speed profile along arc length");
  registry.Add(section, "sample_period", &sample_period_s, "time between waypoints (s)");
  registry.Add(section, "frame", &frame, "name of the output frame");
}

std::string RobotTrajectory::summary() const {
  std::string dev =
      max_deviation_m ? fmt::format(", max deviation {:.4g} m", *max_deviation_m) : std::string();
  return fmt::format("{} waypoints over {:.4g} s along {:.4g} m ({} profile, peak {:.4g} m/s){}",
                     waypoints.size(), duration_s, length_m, profile, peak_speed_m_s, dev);
}

RobotTrajectory ExportTrajectory(const TrajectoryExportOptions& options, const nurbs::Curve& curve,
                                 const nurbs::Points& demo_points,
                                 const std::optional<Eigen::Isometry3d>& frame_from_curve) {
  if (const std::string e = options.Check(); !e.empty()) throw Error(e);
  if (curve.empty()) Fail("trajectory: the curve is empty");
  RobotTrajectory out;
  out.curve = frame_from_curve ? curve.Transformed(*frame_from_curve) : curve;
  out.frame = options.frame;
  out.profile = ToString(options.profile);
  out.speed_m_s = options.speed_m_s;
  out.max_accel_m_s2 = options.max_accel_m_s2;
  const nurbs::Curve& c = out.curve;
  out.length_m = c.Length();
  if (!(out.length_m > 1e-12)) Fail("trajectory: the curve has zero length");
  const Profile profile = MakeProfile(options, out.length_m);
  out.duration_s = profile.duration_s;
  out.peak_speed_m_s = profile.peak_speed;

  const double dt = options.sample_period_s;
  const long steps = std::max(1L, static_cast<long>(std::ceil(out.duration_s / dt - 1e-9)));
  out.waypoints.resize(steps + 1);
  std::vector<double> arc_lengths(steps + 1);
  std::vector<double> speeds(steps + 1);
  for (long i = 0; i <= steps; ++i) {
    Waypoint& w = out.waypoints[i];
    w.t_s = i == steps ? out.duration_s : i * dt;
    const auto [s, sdot] = profile.At(w.t_s);
    w.s_m = i == steps ? out.length_m : s;
    arc_lengths[i] = w.s_m;
    speeds[i] = sdot;
  }
  const std::vector<double> params = c.ParametersAtArcLengths(arc_lengths);
  for (long i = 0; i <= steps; ++i) {
    Waypoint& w = out.waypoints[i];
    w.u = i == 0 ? c.u_min() : (i == steps ? c.u_max() : params[i]);
    const auto d = c.Derivatives(w.u, 1);
    w.position_m = d[0];
    const double speed = d[1].norm();
    w.velocity_m_s =
        speed > 1e-300 ? Eigen::Vector3d(d[1] * (speeds[i] / speed)) : Eigen::Vector3d::Zero();
  }
  if (!demo_points.empty()) {
    nurbs::Points in_frame;
    in_frame.reserve(demo_points.size());
    for (const auto& q : demo_points) {
      if (!q.allFinite()) Fail("trajectory: a demonstration point is not finite");
      in_frame.push_back(frame_from_curve ? nurbs::Point(*frame_from_curve * q) : q);
    }
    double worst = 0.0;
    for (double d : nurbs::DistancesTo(c, in_frame)) worst = std::max(worst, d);
    out.max_deviation_m = worst;
  }
  out.message = "ok";
  return out;
}

namespace {

// Everything but the waypoints.
Json TrajectoryHeadJson(const RobotTrajectory& t) {
  Json j;
  j["frame"] = t.frame;
  j["units"] = {{"length", "m"}, {"time", "s"}};
  j["curve"] = nurbs::CurveToJson(t.curve);
  j["profile"] = t.profile;
  j["speed_m_s"] = t.speed_m_s;
  j["max_accel_m_s2"] = t.max_accel_m_s2;
  j["peak_speed_m_s"] = t.peak_speed_m_s;
  j["length_m"] = t.length_m;
  j["duration_s"] = t.duration_s;
  j["max_deviation_m"] = t.max_deviation_m ? Json(*t.max_deviation_m) : Json(nullptr);
  return j;
}

// One number as nlohmann's dump() writes it: its own to_chars (Grisu2, printf "%g"-like, "1.0"
// for a whole number) and null for a non-finite value.
void AppendJsonNumber(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += "null";
    return;
  }
  std::array<char, 64> buffer;
  const char* end = nlohmann::detail::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  out.append(buffer.data(), static_cast<size_t>(end - buffer.data()));
}

// Appends waypoints [begin, end) of the waypoints array as dump(2) writes it for a top-level
// key (keys in std::map order): "[" before the first, "]" after the last.
void AppendWaypointsJson(std::string& out, const std::vector<Waypoint>& waypoints, size_t begin,
                         size_t end) {
  if (waypoints.empty()) {
    out += "[]";
    return;
  }
  if (begin == 0) out += "[\n";
  for (size_t i = begin; i < end; ++i) {
    const Waypoint& p = waypoints[i];
    const std::pair<const char*, double> fields[] = {{"t", p.t_s},
                                                     {"vx", p.velocity_m_s.x()},
                                                     {"vy", p.velocity_m_s.y()},
                                                     {"vz", p.velocity_m_s.z()},
                                                     {"x", p.position_m.x()},
                                                     {"y", p.position_m.y()},
                                                     {"z", p.position_m.z()}};
    out += "    {\n";
    for (size_t k = 0; k < std::size(fields); ++k) {
      out += "      \"";
      out += fields[k].first;
      out += "\": ";
      AppendJsonNumber(out, fields[k].second);
      out += k + 1 < std::size(fields) ? ",\n" : "\n";
    }
    out += i + 1 < waypoints.size() ? "    },\n" : "    }\n  ]";
  }
}

// The text of TrajectoryJsonText, handed to `emit` in pieces of up to kChunk waypoints, so that
// a file is written through a buffer of 30 KB rather than built whole (200 KB, whose pages cost
// more to fault in on this project's machines than the text costs to write).
void EmitTrajectoryJson(const RobotTrajectory& t, const Json& extra,
                        const std::function<void(std::string_view)>& emit) {
  // The waypoints are most of the file (7 numbers each, 100 a second): a tree of 7-key objects
  // through dump() took 5x the instructions of writing them here (83M against 16M for
  // ch4-exp4's three trajectories). The rest goes through dump(), with a
  // null in the waypoints' place (the only top-level key at that indentation) replaced.
  Json head = TrajectoryHeadJson(t);
  for (const auto& [key, value] : extra.items()) head[key] = value;
  if (extra.contains("waypoints")) {
    emit(head.dump(2) + "\n");
    return;
  }
  head["waypoints"] = nullptr;
  const std::string text = head.dump(2);
  constexpr std::string_view kSlot = "\n  \"waypoints\": null";
  const size_t slot = text.find(kSlot);
  if (slot == std::string::npos) Fail("internal: no waypoints slot in the trajectory JSON");
  const size_t value = slot + kSlot.size() - 4;  // where "null" starts
  emit(std::string_view(text).substr(0, value));
  constexpr size_t kChunk = 150;  // ~200 bytes a waypoint
  std::string chunk;
  chunk.reserve(200 * kChunk + 16);
  const size_t n = t.waypoints.size();
  for (size_t begin = 0; begin < std::max<size_t>(n, 1); begin += kChunk) {
    chunk.clear();
    AppendWaypointsJson(chunk, t.waypoints, begin, std::min(n, begin + kChunk));
    emit(chunk);
  }
  emit(std::string_view(text).substr(value + 4));
  emit("\n");
}

}  // namespace

Json TrajectoryToJson(const RobotTrajectory& t) {
  Json j = TrajectoryHeadJson(t);
  Json w = Json::array();
  for (const auto& p : t.waypoints) {
    w.push_back({{"t", p.t_s},
                 {"x", p.position_m.x()},
                 {"y", p.position_m.y()},
                 {"z", p.position_m.z()},
                 {"vx", p.velocity_m_s.x()},
                 {"vy", p.velocity_m_s.y()},
                 {"vz", p.velocity_m_s.z()}});
  }
  j["waypoints"] = std::move(w);
  return j;
}

void WriteTrajectoryCsv(std::ostream& out, const RobotTrajectory& t) {
  CsvWriter csv(out);
  csv.Row({"t", "x", "y", "z", "vx", "vy", "vz"});
  for (const auto& p : t.waypoints) {
    csv << p.t_s << p.position_m.x() << p.position_m.y() << p.position_m.z() << p.velocity_m_s.x()
        << p.velocity_m_s.y() << p.velocity_m_s.z();
    csv.End();
  }
}

std::string TwinPath(const std::string& json_path, const std::string& suffix) {
  std::string path = json_path;
  if (path.size() > 5 && path.ends_with(".json")) path.resize(path.size() - 5);
  return path + suffix;
}

std::string TrajectoryJsonText(const RobotTrajectory& t, const Json& extra) {
  std::string out;  // one allocation: the file is ~200 bytes a waypoint
  out.reserve(4096 + 200 * t.waypoints.size());
  EmitTrajectoryJson(t, extra, [&](std::string_view piece) { out += piece; });
  return out;
}

void WriteTrajectoryJson(std::ostream& out, const RobotTrajectory& t, const Json& extra) {
  EmitTrajectoryJson(t, extra, [&](std::string_view piece) {
    out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
  });
}

void WriteTrajectoryFiles(const RobotTrajectory& t, const std::string& json_path,
                          std::string csv_path, const Json& extra) {
  if (csv_path.empty()) csv_path = TwinPath(json_path, ".csv");
  if (csv_path == json_path) Fail("trajectory: the CSV and JSON outputs are the same file");
  AtomicFile json(json_path), csv(csv_path);
  WriteTrajectoryJson(json.stream(), t, extra);
  WriteTrajectoryCsv(csv.stream(), t);
  csv.Commit();
  json.Commit();
}

std::string_view ToString(ExportStatus status) {
  switch (status) {
    case ExportStatus::kOk:
      return "ok";
  }
  return {};
}

}  // namespace pbdvr::traj
