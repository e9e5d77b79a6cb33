#include "pbdvr/robot/mobile/mobile_plan.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/nurbs/curve_io.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/robot/mobile/mobile_replan.h"

namespace pbdvr::robot {
namespace {

double WrapAngle(double a) { return std::remainder(a, 2 * M_PI); }

// Name of the wall or table closest to p (for error messages).
std::string NearestObstacle(const FloorMap& map, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  std::string name = "?";
  for (const auto& w : map.walls) {
    if (const double d = DistanceToPolygon(w.polygon, p); d < best)
      best = d, name = "wall " + w.name;
  }
  for (const auto& t : map.tables) {
    if (const double d = DistanceToPolygon(t.polygon, p); d < best)
      best = d, name = "table " + t.name;
  }
  return name;
}

void CheckVia(const FloorMap& map, const MobileBaseModel& base, double margin_m,
              const std::vector<Eigen::Vector2d>& via, const std::string& source) {
  if (via.size() < 2) Fail("{}: needs at least 2 via points, has {}", source, via.size());
  const Eigen::Vector4d b = map.Bounds();
  for (size_t k = 0; k < via.size(); ++k) {
    const Eigen::Vector2d& p = via[k];
    if (p.x() < b[0] || p.y() < b[1] || p.x() > b[2] || p.y() > b[3]) {
      Fail("{}: via point {} ({}, {}) is outside the map", source, k + 1, p.x(), p.y());
    }
    if (!IsBasePositionFree(map, p, base.footprint_radius_m, margin_m)) {
      Fail("{}: via point {} ({}, {}) is inside or within {} m of {}", source, k + 1, p.x(), p.y(),
           base.footprint_radius_m + margin_m, NearestObstacle(map, p));
    }
  }
}

// Headings along a sampled path: central differences, unwrapped (continuous).
std::vector<double> TangentHeadings(const std::vector<Eigen::Vector2d>& p) {
  std::vector<double> yaw(p.size(), 0.0);
  for (size_t k = 0; k < p.size(); ++k) {
    const Eigen::Vector2d d = p[std::min(k + 1, p.size() - 1)] - p[k > 0 ? k - 1 : 0];
    yaw[k] = std::atan2(d.y(), d.x());
    if (k > 0) yaw[k] = yaw[k - 1] + WrapAngle(yaw[k] - yaw[k - 1]);
  }
  return yaw;
}

// Turn on the spot from yaw0 to yaw1 (shortest way) at the constant rate; appends the poses
// after the first. Returns the end yaw (unwrapped).
double TurnOnSpot(const Eigen::Vector2d& at, double yaw0, double yaw1, double rate_rad_s,
                  double max_step_rad, double* t_s, std::vector<TimedBasePose>* poses) {
  const double delta = WrapAngle(yaw1 - yaw0);
  const int n = static_cast<int>(std::ceil(std::abs(delta) / max_step_rad - 1e-9));
  for (int k = 1; k <= n; ++k) {
    *t_s += std::abs(delta) / n / rate_rad_s;
    poses->push_back({*t_s, {at.x(), at.y(), yaw0 + delta * k / n}});
  }
  return yaw0 + delta;
}

ArmStep MakeArmStep(int step, const std::string& name, const MobileBaseModel& base,
                    const RobotModel& arm, const BasePose& pose, const Eigen::VectorXd& from,
                    const Eigen::VectorXd& to, int steps, double t_s) {
  const JointMotion motion = InterpolateJoints(arm, from, to, steps);
  ArmStep s;
  s.step = step;
  s.name = name;
  s.q = motion.q;
  s.t_start_s = t_s;
  s.duration_s = motion.duration_s;
  s.base_pose = pose;
  s.tool_end_m = WorldFromTool(base, arm, pose, to).translation();
  s.ok = motion.within_limits;
  if (!s.ok) s.detail = fmt::format("joint limit violated at posture {}", motion.first_violation);
  return s;
}

// The region of interest: the closest free base pose at the table edge from which the arm
// reaches `target` with the tool pointing down. *reachable tells whether IK found one; the
// pose is then the closest free pose anyway (the arm step fails) or *free is false.
struct WorkPose {
  BasePose pose;
  bool free = false, reachable = false;
  Eigen::VectorXd q;
  double standoff_m = 0.0;
  double tool_error_m = std::numeric_limits<double>::infinity();
};

WorkPose FindWorkPose(const MobilePlanOptions& o, const FloorMap& map, const MobileBaseModel& base,
                      const RobotModel& arm, const MapTable& table, const Eigen::Vector3d& target,
                      const Eigen::Vector2d& last_via) {
  WorkPose best;
  const double clearance = base.footprint_radius_m + o.clearance_margin_m + 1e-3;
  for (double d = 0.0; d <= o.max_standoff_m + 1e-9; d += o.standoff_step_m) {
    const BasePose pose = BasePoseAtTableEdge(table, target.head<2>(), last_via, clearance, d);
    if (!IsBasePositionFree(map, {pose.x_m, pose.y_m}, base.footprint_radius_m,
                            o.clearance_margin_m)) {
      continue;
    }
    if (!best.free) best.pose = pose, best.free = true, best.standoff_m = d;
    const Eigen::Isometry3d world_from_tool = ToolDownPose(target, pose.yaw_rad);
    const Eigen::Isometry3d arm_from_tool =
        WorldFromArmBase(base, pose).inverse() * world_from_tool;
    const IkResult ik = SolveIk(arm, arm_from_tool, base.ready_q, o.ik);
    if (!ik.converged) continue;
    const double err = (WorldFromTool(base, arm, pose, ik.q).translation() - target).norm();
    if (err > o.grasp_tolerance_m) continue;
    best.pose = pose;
    best.reachable = true;
    best.q = ik.q;
    best.standoff_m = d;
    best.tool_error_m = err;
    return best;
  }
  return best;
}

}  // namespace

std::string MobilePlanOptions::Check() const {
  if (!(speed_m_s > 0)) return "mobile.speed_m_s must be positive";
  if (!(turn_rate_rad_s > 0)) return "mobile.turn_rate_rad_s must be positive";
  if (!(sample_spacing_m > 0)) return "mobile.sample_spacing_m must be positive";
  if (!(clearance_margin_m >= 0)) return "mobile.clearance_margin_m must not be negative";
  if (!(max_standoff_m >= 0)) return "mobile.max_standoff_m must not be negative";
  if (!(standoff_step_m > 0)) return "mobile.standoff_step_m must be positive";
  if (!(release_inset_m >= 0)) return "mobile.release_inset_m must not be negative";
  if (ToString(state_space).empty()) return "mobile.state_space must be reedsshepp";
  if (ToString(planner).empty()) return "mobile.planner must be rrtconnect";
  if (!(turning_radius_m >= 0)) return "mobile.turning_radius_m must not be negative";
  if (!(backoff_m > 0)) return "mobile.backoff_m must be positive";
  if (max_planner_iterations < 1) return "mobile.max_planner_iterations must be >= 1";
  if (planner_attempts < 1) return "mobile.planner_attempts must be at least 1";
  if (arm_steps < 1) return "mobile.arm_steps must be at least 1";
  if (!(grasp_tolerance_m > 0)) return "mobile.grasp_tolerance_m must be positive";
  if (!std::isfinite(grasp_height_m)) return "mobile.grasp_height_m must be finite";
  return ik.Check();
}

void MobilePlanOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "speed_m_s", &speed_m_s, "constant base speed along the path, m/s");
  r.Add(s, "turn_rate_rad_s", &turn_rate_rad_s, "constant turn rate for turns on the spot, rad/s");
  r.Renamed(s, "speed_mps", "speed_m_s");
  r.Renamed(s, "turn_rate_radps", "turn_rate_rad_s");
  r.Add(s, "sample_spacing_m", &sample_spacing_m, "arc length between base poses, m");
  r.Add(s, "clearance_margin_m", &clearance_margin_m,
        "footprint disk grown by this must clear walls and tables, m");
  r.Add(s, "max_standoff_m", &max_standoff_m,
        "final pose searched up to this far beyond the closest to the table, m");
  r.Add(s, "standoff_step_m", &standoff_step_m, "step of the final pose search, m");
  r.Add(s, "release_inset_m", &release_inset_m, "release point inside the table edge, m");
  r.AddEnum(s, "state_space", &state_space, kReplanStateSpaceNames,
            "OMPL state space for replanning colliding sections");
  r.AddEnum(s, "planner", &planner, kReplanPlannerNames, "OMPL planner for replanning");
  r.Add(s, "turning_radius_m", &turning_radius_m,
        "replanning turning radius, m (0: 1.1 x speed / turn rate)");
  r.Add(s, "backoff_m", &backoff_m, "replanned sections start this far before a collision, m");
  r.Add(s, "max_planner_iterations", &max_planner_iterations,
        "RRT-Connect iterations per run, 3 runs per attempt (deterministic, not a time limit)");
  r.Add(s, "planner_attempts", &planner_attempts, "replanning attempts per section");
  r.Add(s, "arm_steps", &arm_steps, "joint-space steps per arm motion");
  r.Add(s, "grasp_tolerance_m", &grasp_tolerance_m, "tool to object distance at the grasp, m");
  r.Add(s, "grasp_height_m", &grasp_height_m, "tool point above the object centre, m");
  r.Add(s, "random_seed", &random_seed, "seed of the OMPL replanning");
  ik.Describe(r, "ik");
}

const std::vector<std::string>& Algorithm2StepNames() {
  static const std::vector<std::string> names = {"trajectory specification to approach the object",
                                                 "task demonstration in virtual environment",
                                                 "trajectory specification for release",
                                                 "mobile base navigation towards the object",
                                                 "fold-out of the robot arm",
                                                 "robot arm motion towards the object",
                                                 "object grasping",
                                                 "fold-in of the robot arm",
                                                 "mobile base navigation towards release region",
                                                 "fold-out of the robot arm",
                                                 "robot arm motion towards the goal",
                                                 "release of the grasped object"};
  return names;
}

std::vector<Eigen::Vector2d> ResamplePolyline(const std::vector<Eigen::Vector2d>& polyline,
                                              double spacing_m) {
  if (polyline.size() < 2) Fail("a path needs at least 2 points");
  std::vector<double> s(polyline.size(), 0.0);
  for (size_t k = 1; k < polyline.size(); ++k)
    s[k] = s[k - 1] + (polyline[k] - polyline[k - 1]).norm();
  const double length = s.back();
  if (!(length > 0)) Fail("a path of zero length");
  const int n = std::max(1, static_cast<int>(std::ceil(length / spacing_m - 1e-9)));
  std::vector<Eigen::Vector2d> out;
  size_t seg = 0;
  for (int k = 0; k <= n; ++k) {
    const double target = length * k / n;
    while (seg + 2 < s.size() && s[seg + 1] < target) ++seg;
    const double span = s[seg + 1] - s[seg];
    const double a = span > 0 ? std::clamp((target - s[seg]) / span, 0.0, 1.0) : 0.0;
    out.push_back((1 - a) * polyline[seg] + a * polyline[seg + 1]);
  }
  return out;
}

BasePose BasePoseAtTableEdge(const MapTable& table, const Eigen::Vector2d& target,
                             const Eigen::Vector2d& last_via, double clearance_m,
                             double standoff_m) {
  int edge = 0;
  ClosestBoundaryPoint(table.polygon, last_via, &edge);
  const Eigen::Vector2d a = table.polygon[static_cast<size_t>(edge)];
  const Eigen::Vector2d b = table.polygon[(static_cast<size_t>(edge) + 1) % table.polygon.size()];
  const Eigen::Vector2d dir = (b - a).normalized();
  Eigen::Vector2d normal(dir.y(), -dir.x());
  // Outward: away from the table's centroid.
  if (normal.dot(Centroid(table.polygon) - a) > 0) normal = -normal;
  const double s = std::clamp((target - a).dot(dir), 0.0, (b - a).norm());
  const Eigen::Vector2d position = a + s * dir + normal * (clearance_m + standoff_m);
  const Eigen::Vector2d to_target = target - position;
  return {position.x(), position.y(), std::atan2(to_target.y(), to_target.x())};
}

namespace {

// The via points end at the final pose's position; the path is the curve through them.
void InterpolateVia(const BasePose& final_pose, NavigationPlan* nav) {
  const Eigen::Vector2d final_xy(final_pose.x_m, final_pose.y_m);
  if ((nav->via.back() - final_xy).norm() > 1e-3) {
    nav->via.push_back(final_xy);
  } else {
    nav->via.back() = final_xy;
  }
  nurbs::Points points;
  for (const auto& p : nav->via) points.emplace_back(p.x(), p.y(), 0.0);
  nurbs::InterpolationOptions io;
  nav->curve = nurbs::Interpolate(io, points);
}

// The interpolated path, finely sampled at equal arc length, checked against the map.
struct FinePath {
  double spacing_m = 0.0;  // the step asked for (also the replanner's resolution)
  double ds_m = 0.0;       // the arc length between two samples
  std::vector<double> params;
  std::vector<Eigen::Vector2d> points;
  std::vector<bool> free;
};

FinePath SampleFinePath(const MobilePlanOptions& o, const FloorMap& map,
                        const MobileBaseModel& base, const nurbs::Curve& curve) {
  FinePath f;
  f.spacing_m = std::min(o.sample_spacing_m, 0.02);
  const int n_fine = std::max(2, static_cast<int>(std::ceil(curve.Length() / f.spacing_m)) + 1);
  f.params = curve.EqualArcLengthParameters(n_fine);
  for (double u : f.params) {
    f.points.push_back(curve.Evaluate(u).head<2>());
    f.free.push_back(
        IsBasePositionFree(map, f.points.back(), base.footprint_radius_m, o.clearance_margin_m));
  }
  f.ds_m = curve.Length() / (n_fine - 1);
  return f;
}

double TangentYaw(const nurbs::Curve& curve, double u) {
  const Eigen::Vector3d d = curve.Derivatives(u, 1)[1];
  return std::atan2(d.y(), d.x());
}

// One try (number `attempt`, seeded by it) at replanning the fine samples a..b.
ReplanResult ReplanFineSection(const MobilePlanOptions& o, const FloorMap& map,
                               const MobileBaseModel& base, const nurbs::Curve& curve,
                               const FinePath& f, size_t a, size_t b, int attempt) {
  ReplanRequest rq;
  rq.start = {f.points[a].x(), f.points[a].y(), TangentYaw(curve, f.params[a])};
  rq.goal = {f.points[b].x(), f.points[b].y(), TangentYaw(curve, f.params[b])};
  // Arcs the base drives without stopping: speed over the turn rate, with 10% to spare for
  // the finite-difference headings of the sampled path.
  rq.turning_radius_m =
      o.turning_radius_m > 0 ? o.turning_radius_m : 1.1 * o.speed_m_s / o.turn_rate_rad_s;
  rq.state_space = o.state_space;
  rq.planner = o.planner;
  rq.max_planner_iterations = o.max_planner_iterations;
  rq.random_seed = o.random_seed + 7919 * static_cast<uint64_t>(attempt) + 31 * a;
  rq.bounds = map.Bounds();
  rq.resolution_m = f.spacing_m;
  const double r = base.footprint_radius_m, m = o.clearance_margin_m;
  rq.is_free = [&map, r, m](double x, double y) { return IsBasePositionFree(map, {x, y}, r, m); };
  return ReplanSection(rq);
}

// Colliding runs, each widened by the backoff to free samples; planned one after another.
// Returns the path with the replanned sections in place; records them in nav->replanned and
// clears nav->collision_free at the first run no attempt solves.
std::vector<Eigen::Vector2d> ReplanCollidingRuns(const MobilePlanOptions& o, const FloorMap& map,
                                                 const MobileBaseModel& base, const FinePath& f,
                                                 NavigationPlan* nav) {
  const std::vector<Eigen::Vector2d>& path = f.points;
  const std::vector<bool>& free = f.free;
  std::vector<Eigen::Vector2d> composed;
  nav->collision_free = true;
  size_t next = 0;  // first sample of `path` not yet in `composed`
  for (size_t k = 0; k < path.size(); ++k) {
    if (free[k]) continue;
    size_t k1 = k;
    while (k1 + 1 < path.size() && !free[k1 + 1]) ++k1;
    bool solved = false;
    for (int attempt = 0; attempt < o.planner_attempts && !solved; ++attempt) {
      const auto back = static_cast<size_t>(std::ceil(o.backoff_m * (1 << attempt) / f.ds_m));
      // Never back into the previous section: its end (free) is the lowest start.
      const size_t lo = next == 0 ? 0 : next - 1;
      size_t a = std::max(k > back ? k - back : 0, lo), b = std::min(path.size() - 1, k1 + back);
      while (a > lo && !free[a]) --a;
      while (b + 1 < path.size() && !free[b]) ++b;
      // Later colliding runs inside [a, b] are covered by this section.
      const ReplanResult rr = ReplanFineSection(o, map, base, nav->curve, f, a, b, attempt);
      if (!rr.solved) {
        nav->message = fmt::format(
            "no collision-free path for the section from {:.2f} m to "
            "{:.2f} m: {}",
            a * f.ds_m, b * f.ds_m, rr.message);
        continue;
      }
      solved = true;
      if (a > next) {
        composed.insert(composed.end(), path.begin() + static_cast<long>(next),
                        path.begin() + static_cast<long>(a));
      }
      composed.insert(composed.end(), rr.points.begin(), rr.points.end());
      nav->replanned.push_back(
          {a * f.ds_m, b * f.ds_m, static_cast<int>(rr.states.size()), rr.length_m});
      next = b + 1;
      k = b;
    }
    if (!solved) {
      nav->collision_free = false;
      break;
    }
  }
  composed.insert(composed.end(), path.begin() + static_cast<long>(std::min(next, path.size())),
                  path.end());
  return composed;
}

// Equal arc-length samples (and their headings) on each cusp-free piece of the composed path
// (a Reeds-Shepp path may reverse): the spacing is equal within a piece, and the cusps
// themselves are samples.
void ResampleCuspFreePieces(const std::vector<Eigen::Vector2d>& composed, double spacing_m,
                            std::vector<Eigen::Vector2d>* samples, std::vector<double>* yaw) {
  // Drop repeated points (section joints) before resampling.
  std::vector<Eigen::Vector2d> polyline;
  for (const auto& p : composed) {
    if (polyline.empty() || (p - polyline.back()).norm() > 1e-9) polyline.push_back(p);
  }
  size_t piece_start = 0;
  for (size_t k = 1; k < polyline.size(); ++k) {
    const bool cusp = k + 1 < polyline.size() &&
                      (polyline[k] - polyline[k - 1]).dot(polyline[k + 1] - polyline[k]) < 0;
    if (!cusp && k + 1 < polyline.size()) continue;
    const std::vector<Eigen::Vector2d> piece(polyline.begin() + static_cast<long>(piece_start),
                                             polyline.begin() + static_cast<long>(k) + 1);
    const auto piece_samples = ResamplePolyline(piece, spacing_m);
    const auto piece_yaw = TangentHeadings(piece_samples);
    const size_t skip = samples->empty() ? 0 : 1;  // the cusp is already the last sample
    samples->insert(samples->end(), piece_samples.begin() + static_cast<long>(skip),
                    piece_samples.end());
    yaw->insert(yaw->end(), piece_yaw.begin() + static_cast<long>(skip), piece_yaw.end());
    piece_start = k;
  }
}

// Drives the samples at constant speed from t0_s: a turn on the spot to the first heading
// (from *start_yaw_rad when given), at each bend too sharp to drive and to `final_yaw_rad` at
// the end. Fills nav's poses, stops, largest turn rate, clearance, length and duration.
void DriveSamples(const MobilePlanOptions& o, const FloorMap& map,
                  const std::vector<Eigen::Vector2d>& samples, const std::vector<double>& yaw,
                  const double* start_yaw_rad, double final_yaw_rad, double t0_s,
                  NavigationPlan* nav) {
  double t = t0_s;
  double current_yaw = start_yaw_rad ? *start_yaw_rad : yaw.front();
  nav->poses.push_back({t, {samples[0].x(), samples[0].y(), current_yaw}});
  const double dt = o.sample_spacing_m / o.speed_m_s;  // nominal step
  const double turn_step = o.turn_rate_rad_s * dt;
  current_yaw =
      TurnOnSpot(samples[0], current_yaw, yaw[0], o.turn_rate_rad_s, turn_step, &t, &nav->poses);
  const double offset = current_yaw - yaw[0];  // keeps the unwrapped headings continuous
  nav->min_clearance_m = std::numeric_limits<double>::infinity();
  double offset_k = offset;
  for (size_t k = 0; k < samples.size(); ++k) {
    if (k > 0) {
      // A bend sharper than the turn rate allows while driving (a Reeds-Shepp cusp, a sharp
      // via point): the synchronous drive stops and turns on the spot.
      const double prev = nav->poses.back().pose.yaw_rad;
      const double dt_k = (samples[k] - samples[k - 1]).norm() / o.speed_m_s;
      if (std::abs(yaw[k] + offset_k - prev) > o.turn_rate_rad_s * dt_k * (1 + 1e-9)) {
        const double reached = TurnOnSpot(samples[k - 1], prev, yaw[k] + offset_k,
                                          o.turn_rate_rad_s, turn_step, &t, &nav->poses);
        offset_k = reached - yaw[k];
        ++nav->stops;
      }
      t += dt_k;
      nav->poses.push_back({t, {samples[k].x(), samples[k].y(), yaw[k] + offset_k}});
      const double dyaw =
          nav->poses.back().pose.yaw_rad - nav->poses[nav->poses.size() - 2].pose.yaw_rad;
      nav->max_turn_rate_rad_s = std::max(nav->max_turn_rate_rad_s, std::abs(dyaw) / dt_k);
      const Eigen::Vector2d mid = 0.5 * (samples[k] + samples[k - 1]);
      nav->min_clearance_m = std::min(nav->min_clearance_m, Clearance(map, mid));
    }
    nav->min_clearance_m = std::min(nav->min_clearance_m, Clearance(map, samples[k]));
  }
  nav->path_length_m = 0.0;
  for (size_t k = 1; k < samples.size(); ++k)
    nav->path_length_m += (samples[k] - samples[k - 1]).norm();
  TurnOnSpot(samples.back(), nav->poses.back().pose.yaw_rad, final_yaw_rad, o.turn_rate_rad_s,
             turn_step, &t, &nav->poses);
  nav->duration_s = t - t0_s;
}

// The clearance check of the driven path and the one-line summary of the plan.
void SummariseNavigation(const MobilePlanOptions& o, const MobileBaseModel& base,
                         NavigationPlan* nav) {
  if (nav->collision_free &&
      nav->min_clearance_m <= base.footprint_radius_m + o.clearance_margin_m - 1e-9) {
    nav->collision_free = false;
    nav->message =
        fmt::format("clearance {:.3f} m below the footprint plus margin", nav->min_clearance_m);
  }
  if (nav->collision_free) {
    nav->message = fmt::format(
        "{:.2f} m in {:.1f} s at {} m/s, {} section(s) replanned, {} stop(s) to turn",
        nav->path_length_m, nav->duration_s, o.speed_m_s, nav->replanned.size(), nav->stops);
  }
}

}  // namespace

NavigationPlan PlanNavigation(const MobilePlanOptions& o, const FloorMap& map,
                              const MobileBaseModel& base, const std::vector<Eigen::Vector2d>& via,
                              const BasePose& final_pose, const double* start_yaw_rad, double t0_s,
                              const std::string& name) {
  NavigationPlan nav;
  nav.name = name;
  nav.via = via;
  InterpolateVia(final_pose, &nav);
  const FinePath fine = SampleFinePath(o, map, base, nav.curve);
  const std::vector<Eigen::Vector2d> composed = ReplanCollidingRuns(o, map, base, fine, &nav);
  std::vector<Eigen::Vector2d> samples;
  std::vector<double> yaw;
  ResampleCuspFreePieces(composed, o.sample_spacing_m, &samples, &yaw);
  DriveSamples(o, map, samples, yaw, start_yaw_rad, final_pose.yaw_rad, t0_s, &nav);
  SummariseNavigation(o, base, &nav);
  return nav;
}

namespace {

std::string NameList(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

// The map's entries the plan names; throws for input no plan can use.
struct PlanPlaces {
  const MapTable* table = nullptr;  // the object's
  const MapObject* object = nullptr;
  const MapTable* release_table = nullptr;  // null without a release phase
};

}  // namespace

std::string CheckSpeedsForBase(const MobilePlanOptions& o, const MobileBaseModel& base) {
  if (o.speed_m_s > base.max_speed_m_s) {
    return fmt::format("mobile.speed_m_s {} exceeds the {} maximum of {} m/s", o.speed_m_s,
                       base.name, base.max_speed_m_s);
  }
  if (o.turn_rate_rad_s > base.max_turn_rate_rad_s) {
    return fmt::format("mobile.turn_rate_rad_s {} exceeds the {} maximum of {} rad/s",
                       o.turn_rate_rad_s, base.name, base.max_turn_rate_rad_s);
  }
  return {};
}

namespace {

PlanPlaces CheckPlanInput(const MobilePlanOptions& o, const MobilePlanInput& in) {
  if (const auto why = o.Check(); !why.empty()) throw Error(why);
  const MobileBaseModel& base = in.base;
  if (base.folded_q.size() != in.arm.dof()) {
    Fail("{}: the folded posture has {} joints, arm '{}' has {}", base.source, base.folded_q.size(),
         in.arm.name, in.arm.dof());
  }
  if (const auto why = CheckSpeedsForBase(o, base); !why.empty()) throw Error(why);
  CheckVia(in.map, base, o.clearance_margin_m, in.approach_via, in.approach_via_source);
  PlanPlaces places;
  places.object = in.map.FindObject(in.object, &places.table);
  if (!places.object) {
    Fail("{}: unknown object '{}' (objects: {})", in.map.source, in.object,
         NameList(in.map.ObjectNames()));
  }
  if (in.release_via.empty() && in.release_table.empty()) return places;
  if (in.release_table.empty()) Fail("release via points given without a release table");
  if (in.release_via.empty()) Fail("release table given without release via points");
  CheckVia(in.map, base, o.clearance_margin_m,
           in.release_via.size() == 1
               ? std::vector<Eigen::Vector2d>{in.release_via[0], in.release_via[0]}
               : in.release_via,
           in.release_via_source);
  places.release_table = in.map.FindTable(in.release_table);
  if (!places.release_table) {
    std::vector<std::string> names;
    for (const auto& t : in.map.tables) names.push_back(t.name);
    Fail("{}: unknown table '{}' (tables: {})", in.map.source, in.release_table, NameList(names));
  }
  return places;
}

// The release point: on the edge of `table` nearest `last_via`, moved inwards by `inset_m` (the
// table's centroid when the table is narrower than that), the object resting on the table.
Eigen::Vector3d ReleasePoint(const MapTable& table, const Eigen::Vector2d& last_via, double inset_m,
                             double object_height_m) {
  int edge = 0;
  const Eigen::Vector2d e = ClosestBoundaryPoint(table.polygon, last_via, &edge);
  const Eigen::Vector2d inward = Centroid(table.polygon) - e;
  const Eigen::Vector2d a = table.polygon[static_cast<size_t>(edge)];
  const Eigen::Vector2d b = table.polygon[(static_cast<size_t>(edge) + 1) % table.polygon.size()];
  Eigen::Vector2d n((b - a).normalized().y(), -(b - a).normalized().x());
  if (n.dot(inward) < 0) n = -n;
  Eigen::Vector2d xy = e + inset_m * n;
  if (SignedDistanceToPolygon(table.polygon, xy) > -0.5 * inset_m) xy = Centroid(table.polygon);
  return Eigen::Vector3d(xy.x(), xy.y(), table.height_m + 0.5 * object_height_m);
}

// Algorithm 2 run step by step on a clock: each phase appends its arm steps and its verdict,
// and a failed step makes every later one "skipped".
class Algorithm2Run {
 public:
  Algorithm2Run(const MobilePlanOptions& o, const MobilePlanInput& in, MobilePlanResult* res)
      : o_(o),
        in_(in),
        res_(*res),
        extent_(ArmHorizontalExtent(in.base, in.arm, in.base.folded_q)) {
    res_.steps.resize(12);
    for (int k = 0; k < 12; ++k) {
      res_.steps[k].step = k + 1;
      res_.steps[k].name = Algorithm2StepNames()[k];
    }
  }

  double t() const { return t_; }

  void Verdict(int step, bool ok, std::string detail) {
    MobileStepVerdict& v = res_.steps[step - 1];
    if (res_.failed_step != 0 && step > res_.failed_step) {
      v.verdict = "skipped";
      v.detail = fmt::format("not run after step {} failed", res_.failed_step);
      return;
    }
    v.verdict = ok ? "pass" : "fail";
    v.detail = std::move(detail);
    if (!ok && res_.failed_step == 0) res_.failed_step = step;
  }

  // Steps 4 or 9: drive through `via` to `work` (or fail when no free pose was found).
  void Drive(int step, const std::vector<Eigen::Vector2d>& via, const WorkPose& work,
             const MapTable& table, const double* start_yaw_rad, const std::string& label,
             NavigationPlan* nav) {
    if (!work.free) {
      Verdict(step, false,
              fmt::format("no collision-free base pose at the edge of {}", table.name));
      return;
    }
    *nav = PlanNavigation(o_, in_.map, in_.base, via, work.pose, start_yaw_rad, t_, label);
    t_ += nav->duration_s;
    Verdict(step, nav->collision_free, nav->message);
  }

  // Steps 5-6 or 10-11: fold the arm out, then reach `point` (the `what`) from `work`.
  ArmStep FoldOutAndReach(int first_step, const WorkPose& work, const Eigen::Vector3d& point,
                          const std::string& what) {
    const MobileBaseModel& base = in_.base;
    ArmStep out = Arm(first_step, "fold-out", work.pose, base.folded_q, base.ready_q, o_.arm_steps);
    out.ok = out.ok && extent_ <= base.footprint_radius_m;
    if (out.detail.empty()) {
      out.detail = fmt::format("folded posture {:.3f} m from the base axis (footprint {} m)",
                               extent_, base.footprint_radius_m);
    }
    Verdict(first_step, out.ok, out.detail);
    res_.arm_steps.push_back(out);
    const Eigen::VectorXd target_q = work.reachable ? work.q : base.ready_q;
    ArmStep reach = Arm(first_step + 1, "reach", work.pose, base.ready_q, target_q, o_.arm_steps);
    const double err = (reach.tool_end_m - point).norm();
    reach.ok = reach.ok && work.reachable && err <= o_.grasp_tolerance_m;
    reach.detail = work.reachable ? fmt::format("tool {:.4f} m from the {} at standoff {:.2f} m",
                                                err, what, work.standoff_m)
                                  : fmt::format(
                                        "{} at ({:.2f}, {:.2f}, {:.2f}) out of the {}'s reach from "
                                        "every free base pose at the table edge",
                                        what, point.x(), point.y(), point.z(), in_.arm.name);
    Verdict(first_step + 1, reach.ok, reach.detail);
    res_.arm_steps.push_back(reach);
    return reach;
  }

  // Steps 7 or 12: the gripper closes or opens in 1 s at the reached posture.
  ArmStep Gripper(int step, const std::string& name, const WorkPose& work, const ArmStep& reach) {
    ArmStep g = MakeArmStep(step, name, in_.base, in_.arm, work.pose, reach.q.back(),
                            reach.q.back(), 1, t_);
    g.duration_s = 1.0;  // the gripper's, not the (still) arm's
    t_ += g.duration_s;
    return g;
  }

  void Record(const ArmStep& step) {
    Verdict(step.step, step.ok, step.detail);
    res_.arm_steps.push_back(step);
  }

  // Step 8: the arm folds in with the object.
  void FoldIn(const WorkPose& work, const ArmStep& reach) {
    ArmStep fold = Arm(8, "fold-in", work.pose, reach.q.back(), in_.base.folded_q, o_.arm_steps);
    if (fold.detail.empty()) fold.detail = "arm folded with the object";
    Record(fold);
  }

 private:
  ArmStep Arm(int step, const std::string& name, const BasePose& pose, const Eigen::VectorXd& q0,
              const Eigen::VectorXd& q1, int n) {
    ArmStep s = MakeArmStep(step, name, in_.base, in_.arm, pose, q0, q1, n, t_);
    t_ += s.duration_s;
    return s;
  }

  const MobilePlanOptions& o_;
  const MobilePlanInput& in_;
  MobilePlanResult& res_;
  const double extent_;  // of the folded arm from the base axis
  double t_ = 0.0;
};

// Steps 1-3: the via points and the demonstrated task (CheckPlanInput has checked them).
void InputSteps(const MobilePlanInput& in, const PlanPlaces& places, Algorithm2Run* run,
                MobilePlanResult* res) {
  run->Verdict(1, true, fmt::format("{} via points, all in free space", in.approach_via.size()));
  run->Verdict(2, true,
               res->has_release ? fmt::format("grasp {} on {}, release on {}", in.object,
                                              places.table->name, places.release_table->name)
                                : fmt::format("grasp {} on {}", in.object, places.table->name));
  if (res->has_release) {
    run->Verdict(3, true, fmt::format("{} via points, all in free space", in.release_via.size()));
  } else {
    res->steps[2].verdict = "skipped";
    res->steps[2].detail = "no release phase requested";
  }
}

// Steps 4-8, the approach: region of interest, navigation, fold-out, reach, grasp, fold-in.
// Returns the work pose of the grasp.
WorkPose ApproachAndGrasp(const MobilePlanOptions& o, const MobilePlanInput& in,
                          const PlanPlaces& places, Algorithm2Run* run, MobilePlanResult* res) {
  const MapTable& table = *places.table;
  const Eigen::Vector3d grasp_point =
      places.object->position_m + Eigen::Vector3d(0, 0, o.grasp_height_m);
  const WorkPose grasp =
      FindWorkPose(o, in.map, in.base, in.arm, table, grasp_point, in.approach_via.back());
  if (grasp.free) res->grasp_base_pose = grasp.pose;
  run->Drive(4, in.approach_via, grasp, table, nullptr, "approach", &res->approach);
  if (grasp.free) {
    const ArmStep reach = run->FoldOutAndReach(5, grasp, grasp_point, "object " + in.object);
    ArmStep g = run->Gripper(7, "grasp", grasp, reach);
    g.ok = reach.ok;
    g.detail = reach.ok ? in.object + " attached to the tool" : "nothing to grasp";
    run->Record(g);
    run->FoldIn(grasp, reach);
  }
  return grasp;
}

// Steps 9-12, the release: navigation from the grasp pose, fold-out, reach, release.
void CarryAndRelease(const MobilePlanOptions& o, const MobilePlanInput& in,
                     const PlanPlaces& places, const WorkPose& grasp, Algorithm2Run* run,
                     MobilePlanResult* res) {
  const MapTable& release_table = *places.release_table;
  res->release_point_m = ReleasePoint(release_table, in.release_via.back(), o.release_inset_m,
                                      places.object->size_m.z());
  const Eigen::Vector3d release_tool =
      res->release_point_m + Eigen::Vector3d(0, 0, o.grasp_height_m);
  const WorkPose place =
      FindWorkPose(o, in.map, in.base, in.arm, release_table, release_tool, in.release_via.back());
  std::vector<Eigen::Vector2d> via = {Eigen::Vector2d(grasp.pose.x_m, grasp.pose.y_m)};
  for (const auto& p : in.release_via) {
    if ((p - via.back()).norm() > 1e-2) via.push_back(p);
  }
  if (place.free) res->release_base_pose = place.pose;
  run->Drive(9, via, place, release_table, &grasp.pose.yaw_rad, "release", &res->release);
  if (!place.free) return;
  const ArmStep reach = run->FoldOutAndReach(10, place, release_tool, "release point");
  ArmStep r = run->Gripper(12, "release", place, reach);
  const bool on_table = PolygonContains(release_table.polygon, res->release_point_m.head<2>());
  r.ok = reach.ok && on_table;
  r.detail = r.ok ? fmt::format("{} released on {} at ({:.2f}, {:.2f}, {:.3f})", in.object,
                                release_table.name, res->release_point_m.x(),
                                res->release_point_m.y(), res->release_point_m.z())
                  : "release point not reached";
  run->Record(r);
}

// Steps never reached (after a failure) or not requested; the verdict and its one line.
void Conclude(const MobilePlanInput& in, double t_s, MobilePlanResult* res) {
  for (auto& s : res->steps) {
    if (s.verdict.empty()) {
      s.verdict = "skipped";
      s.detail = res->has_release || s.step < 9
                     ? fmt::format("not run after step {} failed", res->failed_step)
                     : "no release phase requested";
    }
  }
  res->passed = res->failed_step == 0;
  res->summary = res->passed
                     ? fmt::format("mobile plan: pass ({}; {} steps, {:.1f} m driven, {:.1f} s)",
                                   in.object, res->has_release ? 12 : 8,
                                   res->approach.path_length_m + res->release.path_length_m, t_s)
                     : fmt::format("mobile plan: fail at step {} ({}): {}", res->failed_step,
                                   res->steps[res->failed_step - 1].name,
                                   res->steps[res->failed_step - 1].detail);
}

}  // namespace

MobilePlanResult PlanMobileManipulation(const MobilePlanOptions& o, const MobilePlanInput& in) {
  const PlanPlaces places = CheckPlanInput(o, in);
  MobilePlanResult res;
  res.has_release = places.release_table != nullptr;
  res.object_m = places.object->position_m;
  Algorithm2Run run(o, in, &res);
  InputSteps(in, places, &run, &res);
  const WorkPose grasp = ApproachAndGrasp(o, in, places, &run, &res);
  if (res.has_release && grasp.free) CarryAndRelease(o, in, places, grasp, &run, &res);
  Conclude(in, run.t(), &res);
  return res;
}

}  // namespace pbdvr::robot
