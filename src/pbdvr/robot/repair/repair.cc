#include "pbdvr/robot/repair/repair.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/core/plugin.h"
#include "pbdvr/nurbs/curve_io.h"
#include "pbdvr/nurbs/curve_split.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/robot/common/ompl_plugin_api.h"
#include "pbdvr/scene/geometry.h"
#include "pbdvr/scene/scene.h"

namespace pbdvr::robot {
namespace {

// The checks shared by detection, planning and verification.
class Checker {
 public:
  Checker(const RepairOptions& options, const SimulateOptions& simulate, const RobotModel& model,
          const scene::Scene& scene)
      : options_(options),
        simulate_(simulate),
        model_(model),
        scene_(scene),
        world_from_base_(simulate.WorldFromBase()),
        base_from_world_(world_from_base_.inverse()) {
    // As SimulateTrajectory: the gripper may touch the table the object leaves from.
    if (simulate.gripper_may_touch_table) {
      for (const auto& o : scene.objects) {
        if (o.role == scene::Role::kTable) exemptions_.gripper_ignore.push_back(o.name);
      }
    }
  }

  double Sphere(const Eigen::Vector3d& p) const {
    return ToolSphereClearance(scene_, p, options_.tool_radius_m);
  }

  // IK from `seed` (restarts as given) and the arm check; q is set to the solution.
  bool ArmOk(const Eigen::Vector3d& p, const Eigen::VectorXd& seed, int restarts,
             Eigen::VectorXd* q) const {
    IkOptions ik = simulate_.ik;
    ik.restarts = restarts;
    const IkResult sol = SolveIk(model_, base_from_world_ * ToolDownPose(p), seed, ik);
    if (q) *q = sol.q;
    if (!sol.converged) return false;
    if (!simulate_.check_collisions) return true;
    return !FindArmCollision(model_, world_from_base_, sol.q, scene_, simulate_.collision_margin_m,
                             exemptions_)
                .has_value();
  }

  // Why a point is not valid for the planner, for messages.
  std::string Reason(const Eigen::Vector3d& p, const Eigen::VectorXd& seed, double margin) const {
    const double sphere = Sphere(p);
    if (sphere < options_.clearance_m + margin) {
      return fmt::format("tool sphere clearance {:.4f} m", sphere);
    }
    IkOptions ik = simulate_.ik;
    ik.restarts = 2;
    const IkResult sol = SolveIk(model_, base_from_world_ * ToolDownPose(p), seed, ik);
    if (!sol.converged) return "unreachable";
    return FindArmCollision(model_, world_from_base_, sol.q, scene_, simulate_.collision_margin_m,
                            exemptions_)
        .value_or("valid");
  }

  // Valid for the planner: sphere clear by clearance + margin, arm reaches it without collision.
  bool PlanValid(const Eigen::Vector3d& p, const Eigen::VectorXd& seed, double margin) const {
    if (Sphere(p) < options_.clearance_m + margin) return false;
    return ArmOk(p, seed, 2, nullptr);
  }

 private:
  const RepairOptions& options_;
  const SimulateOptions& simulate_;
  const RobotModel& model_;
  const scene::Scene& scene_;
  Eigen::Isometry3d world_from_base_, base_from_world_;
  CollisionExemptions exemptions_;
};

// Samples of a curve every `step` of arc length, followed by IK from sample to sample.
struct Samples {
  std::vector<double> u;
  std::vector<Eigen::Vector3d> p;
  std::vector<Eigen::VectorXd> q;
  std::vector<double> sphere;
  std::vector<bool> bad;
};

Samples RepairSample(const nurbs::Curve& curve, double u0, double u1, double step,
                     const Checker& check, const Eigen::VectorXd& seed, double clearance) {
  Samples s;
  const double length = curve.ArcLength(u0, u1);
  const int n = std::max(2, static_cast<int>(std::ceil(length / step)) + 1);
  // Equal arc-length parameters on [u0, u1] by inverting the cumulative length on a fine grid.
  const int fine = 8 * n;
  std::vector<double> grid(static_cast<size_t>(fine) + 1), cum(grid.size(), 0.0);
  for (int k = 0; k <= fine; ++k) grid[static_cast<size_t>(k)] = u0 + (u1 - u0) * k / fine;
  for (size_t k = 1; k < grid.size(); ++k) {
    cum[k] = cum[k - 1] + (curve.Evaluate(grid[k]) - curve.Evaluate(grid[k - 1])).norm();
  }
  size_t j = 0;
  Eigen::VectorXd q = seed;
  for (int k = 0; k < n; ++k) {
    const double target = cum.back() * k / (n - 1);
    while (j + 1 < cum.size() - 1 && cum[j + 1] < target) ++j;
    const double span = cum[j + 1] - cum[j];
    const double r = span > 0 ? std::clamp((target - cum[j]) / span, 0.0, 1.0) : 0.0;
    const double u = k == 0 ? u0 : k == n - 1 ? u1 : grid[j] + r * (grid[j + 1] - grid[j]);
    const Eigen::Vector3d p = curve.Evaluate(u);
    Eigen::VectorXd next;
    const bool arm = check.ArmOk(p, q, k == 0 ? 8 : 0, &next);
    q = next;
    const double sphere = check.Sphere(p);
    s.u.push_back(u);
    s.p.push_back(p);
    s.q.push_back(q);
    s.sphere.push_back(sphere);
    s.bad.push_back(!arm || sphere < clearance);
  }
  return s;
}

double PolylineLength(const std::vector<Eigen::Vector3d>& path) {
  double l = 0;
  for (size_t k = 1; k < path.size(); ++k) l += (path[k] - path[k - 1]).norm();
  return l;
}

std::vector<Eigen::Vector3d> Resample(const std::vector<Eigen::Vector3d>& path, int count) {
  const double total = PolylineLength(path);
  std::vector<Eigen::Vector3d> out;
  size_t seg = 0;
  double seg_start = 0;
  for (int k = 0; k < count; ++k) {
    const double s = total * k / (count - 1);
    while (seg + 2 < path.size() && seg_start + (path[seg + 1] - path[seg]).norm() < s) {
      seg_start += (path[seg + 1] - path[seg]).norm();
      ++seg;
    }
    const double len = (path[seg + 1] - path[seg]).norm();
    const double r = len > 0 ? std::clamp((s - seg_start) / len, 0.0, 1.0) : 0.0;
    out.push_back(path[seg] + r * (path[seg + 1] - path[seg]));
  }
  out.front() = path.front();
  out.back() = path.back();
  return out;
}

// RRT-Connect from a to b in the box and OMPL's seeded simplifier (libpbdvr_ompl.so); empty
// when no exact solution was found.
std::vector<Eigen::Vector3d> Plan(const RepairOptions& options, const Checker& check,
                                  const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                  const Eigen::VectorXd& seed, double margin, uint64_t seed_u64) {
  OmplBoxPlanRequest request;
  for (int i = 0; i < 3; ++i) {
    request.lo[static_cast<size_t>(i)] = lo[i];
    request.hi[static_cast<size_t>(i)] = hi[i];
    request.start[static_cast<size_t>(i)] = a[i];
    request.goal[static_cast<size_t>(i)] = b[i];
  }
  request.check_step_m = options.check_step_m;
  request.max_iterations = options.max_planner_iterations;
  const auto seed32 = static_cast<std::uint_fast32_t>(seed_u64 ^ (seed_u64 >> 32)) | 1u;
  request.sampler_seed = seed32;
  request.planner_seed = seed32 + 1;
  request.simplifier_seed = seed32 + 2;
  request.is_valid = [&](const std::array<double, 3>& p) {
    return check.PlanValid(Eigen::Vector3d(p[0], p[1], p[2]), seed, margin);
  };
  const OmplBoxPlanResult planned = Plugin<OmplApi>().plan_box(request);
  if (!planned.error.empty()) Fail("repair: planning (OMPL): {}", planned.error);
  if (!planned.solved) return {};
  std::vector<Eigen::Vector3d> path;
  for (const std::array<double, 3>& p : planned.path) path.emplace_back(p[0], p[1], p[2]);
  path.front() = a;
  path.back() = b;
  return path;
}

// Greedy shortcutting: from each vertex jump to the farthest one reachable by a valid segment.
std::vector<Eigen::Vector3d> Shortcut(const std::vector<Eigen::Vector3d>& path,
                                      const Checker& check, const Eigen::VectorXd& seed,
                                      double margin, double step) {
  auto segment_ok = [&](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    const int n = std::max(1, static_cast<int>(std::ceil((y - x).norm() / step)));
    for (int k = 1; k < n; ++k) {
      if (!check.PlanValid(x + (y - x) * (static_cast<double>(k) / n), seed, margin)) return false;
    }
    return true;
  };
  std::vector<Eigen::Vector3d> out{path.front()};
  size_t i = 0;
  while (i + 1 < path.size()) {
    size_t j = path.size() - 1;
    while (j > i + 1 && !segment_ok(path[i], path[j])) --j;
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

nurbs::Curve Remapped(const nurbs::Curve& c, double u0, double u1) {
  std::vector<double> knots = c.knots();
  const double a = knots.front(), b = knots.back();
  for (double& k : knots) k = u0 + (k - a) / (b - a) * (u1 - u0);
  knots.front() = u0;
  knots.back() = u1;
  for (size_t k = 0; k < knots.size(); ++k) {
    if (knots[k] < u0) knots[k] = u0;
    if (knots[k] > u1) knots[k] = u1;
  }
  return nurbs::Curve(c.degree(), knots, c.control_points(), c.weights());
}

}  // namespace

std::string RepairOptions::Check() const {
  for (double v : {tool_radius_m, clearance_m, plan_margin_m, padding_m, bounds_margin_m}) {
    if (!(v >= 0) || !std::isfinite(v)) return "repair distances must be finite and >= 0";
  }
  if (!(check_step_m > 0) || !(resample_step_m > 0) || !std::isfinite(check_step_m) ||
      !std::isfinite(resample_step_m)) {
    return "repair.check_step_m and repair.resample_step_m must be positive";
  }
  if (max_planner_iterations < 1) return "repair.max_planner_iterations must be >= 1";
  return {};
}

void RepairOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "tool_radius_m", &tool_radius_m,
        "radius of the sphere around the tool point standing for the carried object (m)");
  r.Add(s, "clearance_m", &clearance_m, "required distance of that sphere from the scene (m)");
  r.Add(s, "plan_margin_m", &plan_margin_m, "extra clearance while planning (m)");
  r.Add(s, "padding_m", &padding_m, "arc length replanned before and after a collision (m)");
  r.Add(s, "check_step_m", &check_step_m, "curve and edge sampling for collision checks (m)");
  r.Add(s, "resample_step_m", &resample_step_m, "spacing of the refitted section's points (m)");
  r.Add(s, "bounds_margin_m", &bounds_margin_m,
        "planning box: the curve's bounding box grown by this (m)");
  r.Add(s, "max_planner_iterations", &max_planner_iterations,
        "RRT-Connect iterations per plan (deterministic, not a time limit)");
  r.Add(s, "random_seed", &random_seed, "seed of the planner's sampler");
}

double ToolSphereClearance(const scene::Scene& scene, const Eigen::Vector3d& point,
                           double radius_m) {
  const scene::ConvexPart sphere =
      scene::MakeSphere(std::max(radius_m, 1e-4), Eigen::Isometry3d::Identity());
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translation() = point;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& o : scene.objects) {
    if (o.role == scene::Role::kTable) continue;
    for (const auto& part : scene::ConvexParts(o)) {
      const Eigen::Isometry3d world_from_part = o.world_from_object * part.object_from_part;
      if (scene::BoundingDistance(sphere, at, part, world_from_part) > best) continue;
      best = std::min(best, scene::Distance(sphere, at, part, world_from_part).distance_m);
    }
  }
  return best;
}

namespace {

// The colliding runs of `before`, each widened by `pad` samples and then until its ends are
// valid for the planner; merged where they overlap. Empty `*failure` unless a run reaches the
// start or the end of the trajectory with no valid point beyond it.
std::vector<std::pair<size_t, size_t>> CollidingSections(const RepairOptions& options,
                                                         const Checker& check,
                                                         const Samples& before, size_t pad,
                                                         std::string* failure) {
  const size_t n = before.u.size();
  std::vector<std::pair<size_t, size_t>> sections;
  auto where = [&](size_t k) {
    return fmt::format("({:.3f}, {:.3f}, {:.3f}) m", before.p[k].x(), before.p[k].y(),
                       before.p[k].z());
  };
  for (size_t i = 0; i < n;) {
    if (!before.bad[i]) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < n && before.bad[j + 1]) ++j;
    long a = static_cast<long>(i) - static_cast<long>(pad);
    while (a >= 0 && !check.PlanValid(before.p[static_cast<size_t>(a)],
                                      before.q[static_cast<size_t>(a)], options.plan_margin_m)) {
      --a;
    }
    size_t b = j + pad;
    while (b < n && !check.PlanValid(before.p[b], before.q[b], options.plan_margin_m)) ++b;
    if (a < 0 || b >= n) {
      const size_t end = a < 0 ? 0 : n - 1;
      *failure = fmt::format(
          "cannot repair: the trajectory {} in collision (collision from {} to {}; at its {} {}: "
          "{}): no collision-free point {} it to plan from",
          a < 0 ? "starts" : "ends", where(i), where(j), a < 0 ? "start" : "end", where(end),
          check.Reason(before.p[end], before.q[end], options.plan_margin_m),
          a < 0 ? "before" : "after");
      return {};
    }
    if (!sections.empty() && static_cast<size_t>(a) <= sections.back().second) {
      sections.back().second = std::max(sections.back().second, b);
    } else {
      sections.emplace_back(static_cast<size_t>(a), b);
    }
    i = j + 1;
  }
  return sections;
}

// The planner's box: every sample of the trajectory, grown by options.bounds_margin_m.
std::pair<Eigen::Vector3d, Eigen::Vector3d> PlanningBounds(const RepairOptions& options,
                                                           const Samples& before) {
  Eigen::Vector3d lo = before.p.front(), hi = before.p.front();
  for (const auto& p : before.p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= options.bounds_margin_m;
  hi.array() += options.bounds_margin_m;
  return {lo, hi};
}

// The planned path shortcut over its densified vertices, so that the shortcuts may start and
// end between the planner's vertices; two more rounds over the densified shortcut path
// straighten its corners further.
std::vector<Eigen::Vector3d> ShortcutPlan(const RepairOptions& options, const Checker& check,
                                          const std::vector<Eigen::Vector3d>& planned,
                                          const Eigen::VectorXd& q_hint, double margin) {
  auto dense = [&](const std::vector<Eigen::Vector3d>& path) {
    return std::max(
        2, static_cast<int>(std::ceil(PolylineLength(path) / options.resample_step_m)) + 1);
  };
  std::vector<Eigen::Vector3d> path =
      Shortcut(Resample(planned, dense(planned)), check, q_hint, margin, options.check_step_m);
  for (int round = 0; round < 2; ++round) {
    path = Shortcut(Resample(path, dense(path)), check, q_hint, margin, options.check_step_m);
  }
  return path;
}

// `repaired` with sec's parameter span replaced by a curve through sec->path_m, tangent to
// `curve` at both ends.
nurbs::Curve RefitSection(const RepairOptions& options, const nurbs::Curve& curve,
                          const nurbs::Curve& repaired, const RepairedSection& sec) {
  const double length = PolylineLength(sec.path_m);
  const int p = curve.degree();
  const int count =
      std::max(p + 2, static_cast<int>(std::ceil(length / options.resample_step_m)) + 1);
  nurbs::InterpolationOptions interp;
  interp.degree = p;
  interp.use_end_tangents = true;
  interp.start_tangent = curve.Derivatives(sec.u_start, 1)[1].normalized() * length;
  interp.end_tangent = curve.Derivatives(sec.u_end, 1)[1].normalized() * length;
  const nurbs::Curve middle =
      Remapped(nurbs::Interpolate(interp, Resample(sec.path_m, count)), sec.u_start, sec.u_end);
  std::vector<nurbs::Curve> pieces;
  if (sec.u_start > repaired.u_min() + 1e-12) {
    pieces.push_back(nurbs::SplitCurve(repaired, sec.u_start).first);
  }
  pieces.push_back(middle);
  if (sec.u_end < repaired.u_max() - 1e-12) {
    pieces.push_back(nurbs::SplitCurve(repaired, sec.u_end).second);
  }
  return nurbs::JoinCurves(pieces);
}

// The planned path of `sec` (of `curve`, section number s), shortcut over its densified
// vertices and refitted into `repaired`; on success the new curve, else nothing. Up to three
// attempts, each with twice the plan margin of the one before.
std::optional<nurbs::Curve> ReplanSection(const RepairOptions& options, const Checker& check,
                                          const nurbs::Curve& curve, const nurbs::Curve& repaired,
                                          const Eigen::VectorXd& q_hint, size_t s,
                                          const std::pair<Eigen::Vector3d, Eigen::Vector3d>& box,
                                          RepairedSection* sec) {
  double margin = options.plan_margin_m;
  for (int attempt = 1; attempt <= 3; ++attempt, margin *= 2) {
    sec->attempts = attempt;
    if (!check.PlanValid(sec->start_m, q_hint, margin) ||
        !check.PlanValid(sec->end_m, q_hint, margin)) {
      break;  // the ends do not clear a larger margin: no point in widening it
    }
    const uint64_t seed =
        options.random_seed * 7919u + s * 104729u + static_cast<uint64_t>(attempt);
    const auto planned =
        Plan(options, check, sec->start_m, sec->end_m, box.first, box.second, q_hint, margin, seed);
    if (planned.empty()) continue;
    sec->path_m = ShortcutPlan(options, check, planned, q_hint, margin);
    nurbs::Curve candidate = RefitSection(options, curve, repaired, *sec);
    const Samples check_new =
        RepairSample(candidate, sec->u_start, sec->u_end, options.check_step_m, check, q_hint,
                     options.clearance_m);
    if (std::find(check_new.bad.begin(), check_new.bad.end(), true) != check_new.bad.end()) {
      continue;  // the refit cut a corner: plan again with a larger margin
    }
    sec->plan_margin_m = margin;
    sec->length_after_m = candidate.ArcLength(sec->u_start, sec->u_end);
    return candidate;
  }
  return std::nullopt;
}

// The result of a repair that failed: the trajectory as it was, and why.
RepairResult FailedRepair(RepairResult result, const std::string& message,
                          const traj::TrajectoryExportOptions& timing, const nurbs::Curve& curve) {
  result.status = RepairStatus::kFailed;
  result.message = message;
  result.summary = "repair: FAIL, " + result.message;
  result.trajectory = traj::ExportTrajectory(timing, curve);
  result.min_clearance_after_m = result.min_clearance_before_m;
  return result;
}

// The result of a repair with nothing to repair: the trajectory as it was.
RepairResult UnchangedRepair(RepairResult result, const traj::TrajectoryExportOptions& timing,
                             const nurbs::Curve& curve) {
  result.status = RepairStatus::kUnchanged;
  result.trajectory = traj::ExportTrajectory(timing, curve);
  result.min_clearance_after_m = result.min_clearance_before_m;
  result.summary =
      fmt::format("repair: nothing to repair (tool sphere clearance {:.4f} m, arm collision-free)",
                  result.min_clearance_before_m);
  return result;
}

std::string RepairFailureMessage(const RepairOptions& options, const RepairedSection& sec) {
  return fmt::format(
      "cannot repair the collision between ({:.3f}, {:.3f}, {:.3f}) and ({:.3f}, "
      "{:.3f}, {:.3f}) m: RRT-Connect found no collision-free path within {} "
      "iterations",
      sec.start_m.x(), sec.start_m.y(), sec.start_m.z(), sec.end_m.x(), sec.end_m.y(),
      sec.end_m.z(), options.max_planner_iterations);
}

// The repaired curve's clearance, trajectory and summary.
void FinishRepair(const RepairOptions& options, const Checker& check, const RobotModel& model,
                  const traj::TrajectoryExportOptions& timing, RepairResult* result) {
  result->status = RepairStatus::kRepaired;
  const nurbs::Curve& repaired = result->curve;
  const Samples after =
      RepairSample(repaired, repaired.u_min(), repaired.u_max(), options.check_step_m, check,
                   model.Home(), options.clearance_m);
  result->min_clearance_after_m = *std::min_element(after.sphere.begin(), after.sphere.end());
  result->trajectory = traj::ExportTrajectory(timing, repaired);
  double replaced = 0, planned = 0;
  for (const auto& sec : result->sections) {
    replaced += sec.length_before_m;
    planned += sec.length_after_m;
  }
  result->summary = fmt::format(
      "repair: {} section(s) replanned ({:.3f} m of path replaced by {:.3f} m); tool sphere "
      "clearance {:.4f} -> {:.4f} m; {}",
      result->sections.size(), replaced, planned, result->min_clearance_before_m,
      result->min_clearance_after_m, result->trajectory.summary());
}

}  // namespace

RepairResult RepairTrajectory(const RepairOptions& options, const SimulateOptions& simulate,
                              const RobotModel& model, const nurbs::Curve& curve,
                              const traj::TrajectoryExportOptions& timing,
                              const scene::Scene& scene) {
  if (const auto why = options.Check(); !why.empty()) throw Error(why);
  if (const auto why = simulate.Check(); !why.empty()) throw Error(why);
  if (curve.empty()) Fail("repair: the trajectory has no curve");
  const Checker check(options, simulate, model, scene);
  RepairResult result;
  result.curve = curve;
  const Samples before = RepairSample(curve, curve.u_min(), curve.u_max(), options.check_step_m,
                                      check, model.Home(), options.clearance_m);
  result.min_clearance_before_m = *std::min_element(before.sphere.begin(), before.sphere.end());
  const double step = curve.Length() / static_cast<double>(before.u.size() - 1);
  const size_t pad = static_cast<size_t>(std::ceil(options.padding_m / step));
  std::string failure;
  const auto sections = CollidingSections(options, check, before, pad, &failure);
  if (!failure.empty()) return FailedRepair(std::move(result), failure, timing, curve);
  if (sections.empty()) return UnchangedRepair(std::move(result), timing, curve);

  const auto box = PlanningBounds(options, before);
  nurbs::Curve repaired = curve;
  for (size_t s = 0; s < sections.size(); ++s) {
    const size_t a = sections[s].first, b = sections[s].second;
    RepairedSection sec;
    sec.u_start = before.u[a];
    sec.u_end = before.u[b];
    sec.start_m = before.p[a];
    sec.end_m = before.p[b];
    sec.length_before_m = curve.ArcLength(sec.u_start, sec.u_end);
    auto candidate = ReplanSection(options, check, curve, repaired, before.q[a], s, box, &sec);
    if (!candidate) {
      return FailedRepair(std::move(result), RepairFailureMessage(options, sec), timing, curve);
    }
    repaired = std::move(*candidate);
    result.sections.push_back(std::move(sec));
  }
  result.curve = repaired;
  FinishRepair(options, check, model, timing, &result);
  return result;
}

std::string_view ToString(RepairStatus status) {
  switch (status) {
    case RepairStatus::kUnchanged:
      return "unchanged";
    case RepairStatus::kRepaired:
      return "repaired";
    case RepairStatus::kFailed:
      return "failed";
  }
  return {};
}

}  // namespace pbdvr::robot
