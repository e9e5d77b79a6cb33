// Robot-ready trajectory export against closed-form speed profiles.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/traj/trajectory_export.h"
#include "testing/library_error.h"
#include "testing/temp_dir.h"

namespace pbdvr::traj {
namespace {

nurbs::Curve Line(double length) {
  return nurbs::Curve(1, {0, 0, 1, 1}, {{0, 0, 0}, {length, 0, 0}});
}

nurbs::Curve QuarterCircle(double r) {
  return nurbs::Curve(2, {0, 0, 0, 1, 1, 1}, {{r, 0, 0}, {r, r, 0}, {0, r, 0}},
                      {1.0, std::sqrt(0.5), 1.0});
}

TEST(TrajectoryExport, TrapezoidOnALineMatchesTheClosedForm) {
  TrajectoryExportOptions o;  // 0.1 m/s, 0.5 m/s^2
  const RobotTrajectory t = ExportTrajectory(o, Line(1.0));
  // Accelerate 0.2 s over 0.01 m, cruise 0.98 m at 0.1 m/s, decelerate 0.2 s.
  EXPECT_NEAR(t.duration_s, 0.2 + 9.8 + 0.2, 1e-12);
  EXPECT_NEAR(t.length_m, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.peak_speed_m_s, 0.1);
  ASSERT_GE(t.waypoints.size(), 1000u);
  for (const auto& w : t.waypoints) {
    double s = 0.0, v = 0.0;
    if (w.t_s < 0.2) {
      s = 0.25 * w.t_s * w.t_s, v = 0.5 * w.t_s;
    } else if (w.t_s <= 10.0) {
      s = 0.01 + 0.1 * (w.t_s - 0.2), v = 0.1;
    } else {
      const double r = 10.2 - w.t_s;
      s = 1.0 - 0.25 * r * r, v = 0.5 * r;
    }
    EXPECT_NEAR(w.position_m.x(), s, 1e-9) << w.t_s;
    EXPECT_NEAR(w.velocity_m_s.x(), v, 1e-9) << w.t_s;
    EXPECT_NEAR(w.position_m.y(), 0.0, 1e-15);
  }
  EXPECT_DOUBLE_EQ(t.waypoints.back().t_s, t.duration_s);
  EXPECT_EQ(t.waypoints.back().position_m, Eigen::Vector3d(1, 0, 0));
  EXPECT_FALSE(t.max_deviation_m.has_value());
}

TEST(TrajectoryExport, ShortPathGivesATriangle) {
  TrajectoryExportOptions o;
  const RobotTrajectory t = ExportTrajectory(o, Line(0.01));
  EXPECT_NEAR(t.peak_speed_m_s, std::sqrt(0.5 * 0.01), 1e-12);
  EXPECT_NEAR(t.duration_s, 2.0 * std::sqrt(0.01 / 0.5), 1e-12);
}

TEST(TrajectoryExport, MinimumJerkRespectsBothLimits) {
  for (double length : {0.05, 2.0}) {  // acceleration-limited, then speed-limited
    TrajectoryExportOptions o;
    o.profile = SpeedProfile::kMinJerk;
    o.sample_period_s = 0.004;
    const RobotTrajectory t = ExportTrajectory(o, Line(length));
    const double speed_T = 1.875 * length / 0.1,
                 accel_T = std::sqrt(5.773502691896258 * length / 0.5);
    EXPECT_NEAR(t.duration_s, std::max(speed_T, accel_T), 1e-12);
    double vmax = 0, amax = 0;
    for (size_t i = 0; i < t.waypoints.size(); ++i) {
      vmax = std::max(vmax, t.waypoints[i].velocity_m_s.norm());
      if (i > 0 && i + 1 < t.waypoints.size()) {
        const double dt = t.waypoints[i].t_s - t.waypoints[i - 1].t_s;
        amax = std::max(amax, std::abs(t.waypoints[i + 1].velocity_m_s.x() -
                                       t.waypoints[i - 1].velocity_m_s.x()) /
                                  (2 * dt));
      }
    }
    EXPECT_LE(vmax, 0.1 * (1 + 1e-9));
    EXPECT_LE(amax, 0.5 * (1 + 1e-3));
    // The binding limit is reached.
    if (speed_T > accel_T) {
      EXPECT_NEAR(vmax, 0.1, 1e-4);
    } else {
      EXPECT_NEAR(amax, 0.5, 5e-3);
    }
    EXPECT_NEAR(t.waypoints.back().velocity_m_s.norm(), 0.0, 1e-12);
  }
}

TEST(TrajectoryExport, FollowsArcLengthOnACurve) {
  TrajectoryExportOptions o;
  o.speed_m_s = 0.2;
  o.max_accel_m_s2 = 1.0;
  const RobotTrajectory t = ExportTrajectory(o, QuarterCircle(0.5));
  EXPECT_NEAR(t.length_m, 0.25 * 3.141592653589793, 1e-10);
  for (const auto& w : t.waypoints) {
    EXPECT_NEAR(w.position_m.norm(), 0.5, 1e-12);
    // Arc length travelled is the angle times the radius.
    const double angle = std::atan2(w.position_m.y(), w.position_m.x());
    EXPECT_NEAR(0.5 * angle, w.s_m, 1e-8);
    // Velocity is tangent to the circle.
    EXPECT_NEAR(w.velocity_m_s.dot(w.position_m), 0.0, 1e-9);
  }
}

TEST(TrajectoryExport, TransformAndDeviation) {
  TrajectoryExportOptions o;
  o.frame = "world";
  Eigen::Isometry3d world_from_transmitter = Eigen::Isometry3d::Identity();
  world_from_transmitter.translate(Eigen::Vector3d(0.1, 0.2, 0.3));
  world_from_transmitter.rotate(
      Eigen::AngleAxisd(0.5 * 3.141592653589793, Eigen::Vector3d::UnitZ()));
  const nurbs::Points demo = {{0.5, 0.01, 0.0}, {0.2, -0.03, 0.0}};
  const RobotTrajectory t = ExportTrajectory(o, Line(1.0), demo, world_from_transmitter);
  EXPECT_EQ(t.frame, "world");
  ASSERT_TRUE(t.max_deviation_m.has_value());
  EXPECT_NEAR(*t.max_deviation_m, 0.03, 1e-12);
  // The line along transmitter x runs along world y from (0.1, 0.2, 0.3).
  EXPECT_LT((t.waypoints.front().position_m - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), 1e-12);
  EXPECT_LT((t.waypoints.back().position_m - Eigen::Vector3d(0.1, 1.2, 0.3)).norm(), 1e-12);
  EXPECT_LT((t.curve.control_points()[1] - Eigen::Vector3d(0.1, 1.2, 0.3)).norm(), 1e-12);
}

TEST(TrajectoryExport, FilesAndErrors) {
  const RobotTrajectory t = ExportTrajectory({}, Line(0.3));
  const Json j = TrajectoryToJson(t);
  EXPECT_EQ(j["waypoints"].size(), t.waypoints.size());
  EXPECT_TRUE(j["max_deviation_m"].is_null());
  EXPECT_EQ(j["curve"]["degree"], 1);
  std::ostringstream csv;
  WriteTrajectoryCsv(csv, t);
  EXPECT_EQ(csv.str().substr(0, 17), "t,x,y,z,vx,vy,vz\n");
  {
    const pbdvr::testing::TempDir dir;
    WriteTrajectoryFiles(t, dir.Path("t.json"));
    EXPECT_TRUE(std::filesystem::exists(dir.Path("t.json")));
    EXPECT_TRUE(std::filesystem::exists(dir.Path("t.csv")));
  }

  TrajectoryExportOptions bad;
  bad.speed_m_s = -1;
  EXPECT_FALSE(bad.Check().empty());
  EXPECT_EQ(pbdvr::testing::LibraryErrorOf([&] { ExportTrajectory(bad, Line(1)); }), bad.Check());
  bad = {};
  bad.profile = static_cast<SpeedProfile>(7);  // no such profile
  EXPECT_FALSE(bad.Check().empty());
  EXPECT_EQ(pbdvr::testing::LibraryErrorOf([&] { ExportTrajectory(bad, Line(1)); }), bad.Check());
  EXPECT_THROW(ExportTrajectory({}, nurbs::Curve(1, {0, 0, 1, 1}, {{1, 1, 1}, {1, 1, 1}})), Error);
  EXPECT_THROW(ExportTrajectory({}, Line(1), {{NAN, 0, 0}}), Error);
}

// The profile goes to and from JSON by name (robot::TrajectoryTiming assigns the JSON's
// "profile" to the options); an unknown name fails Check() as the string field did.
TEST(TrajectoryExport, ProfileJsonIsItsName) {
  EXPECT_EQ(Json(SpeedProfile::kMinJerk), Json("minjerk"));
  TrajectoryExportOptions o;
  o.profile = Json("minjerk");
  EXPECT_EQ(o.profile, SpeedProfile::kMinJerk);
  o.profile = Json("cubic");
  EXPECT_EQ(o.Check(), "trajectory profile must be trapezoid or minjerk");
}

// The files' JSON text is dump(2) of TrajectoryToJson with the extra fields, byte for byte:
// on real trajectories, with extra keys on both sides of "waypoints", and on the numbers that
// nlohmann writes its own way (whole numbers as "1.0", -0.0, exponents, non-finite as null).
TEST(TrajectoryExport, JsonTextIsDumpOfTheTree) {
  const auto dump = [](const RobotTrajectory& t, const Json& extra) {
    Json j = TrajectoryToJson(t);
    for (const auto& [key, value] : extra.items()) j[key] = value;
    return j.dump(2) + "\n";
  };
  TrajectoryExportOptions minjerk;
  minjerk.profile = SpeedProfile::kMinJerk;
  RobotTrajectory t = ExportTrajectory(minjerk, QuarterCircle(0.5), {{0.5, 0.1, 0.0}});
  const Json extra = {{"aaa", 1}, {"joints", {{"names", {"j1", "j2"}}}}, {"zzz", {1.5, -2}}};
  EXPECT_EQ(TrajectoryJsonText(t), dump(t, Json::object()));
  EXPECT_EQ(TrajectoryJsonText(t, extra), dump(t, extra));
  ASSERT_GE(t.waypoints.size(), 3u);
  t.waypoints[1].position_m = {1.0, -0.0, 1e-300};
  t.waypoints[1].velocity_m_s = {1e20, 123456789012345678.0, 0.0001};
  t.waypoints[2].position_m = {NAN, INFINITY, 1e-5};
  EXPECT_EQ(TrajectoryJsonText(t, extra), dump(t, extra));
  const Json back = Json::parse(TrajectoryJsonText(t));
  EXPECT_EQ(back["waypoints"][1]["y"].get<double>(), 0.0);
  EXPECT_TRUE(back["waypoints"][2]["x"].is_null());
  EXPECT_EQ(TrajectoryJsonText(t, {{"waypoints", "replaced"}}),
            dump(t, {{"waypoints", "replaced"}}));
  t.waypoints.clear();
  EXPECT_EQ(TrajectoryJsonText(t), dump(t, Json::object()));
}

// The files are written in pieces of 150 waypoints: the same bytes as the text built whole, on
// trajectories of none, one, 150, 151 and several hundred waypoints.
TEST(TrajectoryExport, JsonWrittenInPiecesIsTheWholeText) {
  TrajectoryExportOptions slow;
  slow.speed_m_s = 0.05;
  const RobotTrajectory full = ExportTrajectory(slow, QuarterCircle(0.5), {});
  ASSERT_GT(full.waypoints.size(), 400u);
  const Json extra = {{"aaa", 1}, {"zzz", {1.5, -2}}};
  for (const size_t n : {size_t{0}, size_t{1}, size_t{150}, size_t{151}, full.waypoints.size()}) {
    RobotTrajectory t = full;
    t.waypoints.resize(n);
    std::ostringstream out;
    WriteTrajectoryJson(out, t, extra);
    EXPECT_EQ(out.str(), TrajectoryJsonText(t, extra)) << n;
  }
}

}  // namespace
}  // namespace pbdvr::traj
