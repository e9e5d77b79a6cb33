#pragma once
// Robot-ready trajectories from a fitted NURBS path (DESIGN.md "Robot-ready trajectory JSON"):
// time-stamped waypoints along the curve at a cruise speed with an acceleration limit, using a
// trapezoidal or a minimum-jerk speed profile along arc length; the curve itself, its frame and
// units, and the largest deviation from the demonstration points when they are given. An
// optional rigid transform (for example the session's world_from_transmitter) expresses the
// curve and waypoints in the simulation frame.
//
// Profiles (s = arc length, L = curve length, v = speed_m_s, a = max_accel_m_s2):
// - trapezoid: accelerate at a to v, cruise, decelerate at a; a triangle (peak sqrt(a L) < v)
//   when the curve is too short to reach v.
// - minjerk: s(t) = L (10 r^3 - 15 r^4 + 6 r^5), r = t / T, with the shortest T whose peak speed
//   (1.875 L / T) and peak acceleration (5.7735 L / T^2) stay within v and a.

#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/core/json.h"
#include "pbdvr/nurbs/curve.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::traj {

enum class SpeedProfile { kTrapezoid, kMinJerk };
inline constexpr EnumName<SpeedProfile> kSpeedProfileNames[] = {
    {SpeedProfile::kTrapezoid, "trapezoid"}, {SpeedProfile::kMinJerk, "minjerk"}};
// The profile's option name ("trapezoid", "minjerk"), also RobotTrajectory::profile and the
// JSON's "profile"; empty for a value outside the enum.
inline std::string_view ToString(SpeedProfile p) { return NameOf(p, kSpeedProfileNames); }
// JSON holds the name, as the trajectory JSON's "profile" (robot::TrajectoryTiming reads it back
// into the options); a name that is no profile gives a value outside the enum, which Check()
// refuses. Without these nlohmann would write and expect the enumerator's integer.
inline void to_json(Json& j, SpeedProfile p) { j = std::string(ToString(p)); }
inline void from_json(const Json& j, SpeedProfile& p) {
  p = FromName(j.get<std::string>(), kSpeedProfileNames).value_or(static_cast<SpeedProfile>(-1));
}

struct TrajectoryExportOptions {
  double speed_m_s = 0.1;       // cruise speed along the path
  double max_accel_m_s2 = 0.5;  // limit on the tangential acceleration
  SpeedProfile profile = SpeedProfile::kTrapezoid;
  double sample_period_s = 0.01;  // time between waypoints (the last one lands at the end)
  std::string frame = "world";    // name of the frame the output is expressed in
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct Waypoint {
  double t_s = 0.0;
  double s_m = 0.0;  // arc length from the start
  double u = 0.0;    // curve parameter
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
};

enum class ExportStatus { kOk };
// The status as a name in lower snake case (e.g. "ok"); empty for a value outside the enum.
std::string_view ToString(ExportStatus status);

struct RobotTrajectory {
  ExportStatus status = ExportStatus::kOk;
  std::string message;
  nurbs::Curve curve;  // in `frame`
  std::string frame = "world";
  std::string units = "m";
  std::string profile;  // ToString(SpeedProfile) (text: read back from JSON as written)
  double speed_m_s = 0.0;
  double max_accel_m_s2 = 0.0;
  double length_m = 0.0;
  double duration_s = 0.0;
  double peak_speed_m_s = 0.0;            // reached speed (below speed_m_s for a triangle profile)
  std::optional<double> max_deviation_m;  // demo points to curve, when demos were given
  std::vector<Waypoint> waypoints;
  std::string summary() const;  // one line
};

// Builds the trajectory. `demo_points` (may be empty) are in the curve's frame; when
// `frame_from_curve` is given, curve, waypoints and deviation are expressed in options.frame
// through it. Throws pbdvr::Error for invalid options or a curve of zero length.
RobotTrajectory ExportTrajectory(const TrajectoryExportOptions& options, const nurbs::Curve& curve,
                                 const nurbs::Points& demo_points = {},
                                 const std::optional<Eigen::Isometry3d>& frame_from_curve = {});

// {"frame", "units", "curve": {curve JSON}, "profile", "speed_m_s", "max_accel_m_s2",
//  "length_m", "duration_s", "max_deviation_m" (or null), "waypoints": [{"t","x","y","z","vx",
//  "vy","vz"}...]}.
Json TrajectoryToJson(const RobotTrajectory& trajectory);
// TrajectoryToJson(trajectory) with `extra`'s top-level fields set, as dump(2) writes it plus a
// newline (the same bytes), written faster: the trajectory JSON files' text.
std::string TrajectoryJsonText(const RobotTrajectory& trajectory,
                               const Json& extra = Json::object());
// The same text written to `out` in pieces (the trajectory JSON files).
void WriteTrajectoryJson(std::ostream& out, const RobotTrajectory& trajectory,
                         const Json& extra = Json::object());
// CSV `t,x,y,z,vx,vy,vz`, one row per waypoint.
void WriteTrajectoryCsv(std::ostream& out, const RobotTrajectory& trajectory);
// The CSV twin's default path: json_path with ".json" replaced by `suffix` (".csv").
std::string TwinPath(const std::string& json_path, const std::string& suffix);
// Writes JSON at json_path and its CSV twin at csv_path, both atomically (csv_path empty:
// TwinPath(json_path, ".csv")). `extra` (an object) adds top-level fields to the JSON, e.g. the
// joint trajectory when a robot is named.
void WriteTrajectoryFiles(const RobotTrajectory& trajectory, const std::string& json_path,
                          std::string csv_path = {}, const Json& extra = Json::object());

}  // namespace pbdvr::traj
