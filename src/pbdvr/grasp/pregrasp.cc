#include "pbdvr/grasp/pregrasp.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/grasp/session_postures.h"
#include "pbdvr/session/session.h"

namespace pbdvr::grasp {

std::string PregraspOptions::Check() const {
  if (grasp < 1) return "pregrasp.grasp must be >= 1";
  if (station < 1 || station > 4) return "pregrasp.station must be 1..4";
  if (!(approach_s >= 0.0)) return "pregrasp.approach_s must be >= 0";
  if (!(min_step_m >= 0.0)) return "pregrasp.min_step_m must be >= 0";
  if (!(preshape_fraction > 0.0 && preshape_fraction <= 1.0)) {
    return "pregrasp.preshape_fraction must be in (0, 1]";
  }
  if (std::string why = fit.Check(); !why.empty()) return why;
  return trajectory.Check();
}

void PregraspOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "grasp", &grasp, "which grasp event of the session to plan for (1 = first)");
  r.Add(s, "station", &station, "tracker station on the hand (1..4)");
  r.Add(
      s, "approach_s", &approach_s,
      "approach starts this long before the grasp (s); 0 = from the previous release/trial_start");
  r.Add(s, "min_step_m", &min_step_m, "drop path samples closer than this to the previous (m)");
  r.Add(s, "preshape_fraction", &preshape_fraction,
        "preshape = this fraction of the grasp flexions");
  r.Add(s, "barrett", &barrett_file,
        "Barrett mapping JSON (empty: built-in = datasets/grasp/barrett.json)");
  r.Add(s, "database", &database_file,
        "grasp database JSON (pbdvr grasp map); empty: map the demonstration");
  r.Add(s, "user", &user, "database user (empty: the session's subject)");
  fit.Describe(r, "fit");
  trajectory.Describe(r, "trajectory");
}

PregraspPlan PlanPregrasp(const PregraspOptions& options, const std::string& path) {
  if (const std::string why = options.Check(); !why.empty()) throw Error(why);
  const BarrettConfig barrett = options.barrett_file.empty()
                                    ? DefaultBarrettConfig()
                                    : ReadBarrettConfig(options.barrett_file);
  SessionPostureOptions po;
  po.station = options.station;
  const std::vector<Posture> postures = PosturesFromSession(po, path);
  if (options.grasp > static_cast<int>(postures.size())) {
    Fail("{}: grasp {} requested but the session has {} grasp event(s)", path, options.grasp,
         postures.size());
  }
  const session::SessionReader reader(path);
  std::vector<session::Event> events = reader.Events();
  std::vector<size_t> grasp_idx;
  for (size_t i = 0; i < events.size(); ++i) {
    if (events[i].kind == "grasp") grasp_idx.push_back(i);
  }
  const size_t gi = grasp_idx[static_cast<size_t>(options.grasp - 1)];
  const session::Event& g = events[gi];
  PregraspPlan plan;
  const Posture& posture = postures[static_cast<size_t>(options.grasp - 1)];
  plan.subject = posture.subject;
  plan.object = g.object;
  plan.grasp_t_s = g.t_ns * 1e-9;
  plan.label = posture.label;
  int64_t start_ns = reader.TimeSpan().first;
  if (options.approach_s > 0.0) {
    start_ns = g.t_ns - static_cast<int64_t>(std::llround(options.approach_s * 1e9));
  } else {
    for (size_t i = gi; i-- > 0;) {
      if (events[i].kind == "release" || events[i].kind == "trial_start") {
        start_ns = events[i].t_ns;
        break;
      }
    }
  }
  const Eigen::Isometry3d world_from_transmitter =
      reader.Transform("world", "transmitter").value_or(Eigen::Isometry3d::Identity());
  nurbs::Points points;
  std::vector<Eigen::Quaterniond> rotations;
  for (const auto& s : reader.TrackerSamples({start_ns, g.t_ns + 1}, {}, options.station)) {
    const Eigen::Isometry3d world_from_hand =
        world_from_transmitter * s.transmitter_from_receiver();
    const Eigen::Vector3d p = world_from_hand.translation();
    if (!p.allFinite()) Fail("{}: tracker sample at {:.3f} s is not finite", path, s.t_ns * 1e-9);
    if (!points.empty() && (p - points.back()).norm() < options.min_step_m) {
      rotations.back() = Eigen::Quaterniond(world_from_hand.rotation());  // keep the latest
      points.back() = p;
      continue;
    }
    points.push_back(p);
    rotations.emplace_back(world_from_hand.rotation());
  }
  plan.path_samples = static_cast<int>(points.size());
  if (points.size() < 2) {
    Fail("{}: grasp {}: the approach has {} distinct tracker position(s) (station {}); need 2",
         path, options.grasp, points.size(), options.station);
  }
  plan.fit = nurbs::FitWithinErrorBound(options.fit, points);
  if (plan.fit.status == nurbs::FitStatus::kToleranceNotMet) {
    plan.status = PregraspPlan::Status::kToleranceNotMet;
    plan.message = plan.fit.message;
  }
  plan.trajectory = traj::ExportTrajectory(options.trajectory, plan.fit.curve, points);
  // Orientation at each waypoint: slerp between the tracker samples whose fitted parameters
  // bracket the waypoint's curve parameter.
  const auto& params = plan.fit.params;
  for (const auto& w : plan.trajectory.waypoints) {
    const auto it = std::upper_bound(params.begin(), params.end(), w.u);
    size_t k = it == params.begin() ? 0 : static_cast<size_t>(it - params.begin()) - 1;
    k = std::min(k, params.size() - 2);
    const double span = params[k + 1] - params[k];
    const double f = span > 0 ? std::clamp((w.u - params[k]) / span, 0.0, 1.0) : 0.0;
    plan.orientations.push_back(rotations[k].slerp(f, rotations[k + 1]).normalized());
  }
  // Barrett values: the user's database entry for the demonstrated grasp, else the mapped
  // demonstration posture.
  if (!options.database_file.empty()) {
    const GraspDatabase db =
        GraspDatabaseFromJson(ReadJsonFile(options.database_file), options.database_file);
    if (posture.label == 0) {
      Fail("{}: grasp {} has no label in its event data; the database needs one", path,
           options.grasp);
    }
    plan.barrett_label = BarrettGroup(barrett, posture.label);
    const std::string user = options.user.empty() ? plan.subject : options.user;
    plan.grasp_rad = db.Query(user, plan.barrett_label).joints_rad;
    plan.barrett_source = "database";
  } else {
    plan.barrett_label = posture.label ? BarrettGroup(barrett, posture.label) : 0;
    plan.grasp_rad = MapToBarrett(barrett, posture.angles_rad).joints_rad;
    plan.barrett_source = "demonstration";
  }
  plan.preshape_rad = plan.grasp_rad;
  for (size_t k = 0; k < 3; ++k) plan.preshape_rad[k] *= options.preshape_fraction;
  plan.preshape_distal_rad = BarrettDistal(barrett, plan.preshape_rad);
  plan.summary = fmt::format(
      "pregrasp for grasp {} ({}) at {:.2f} s: {} path samples, NURBS {} control points, "
      "max error {:.4f} m, {:.3f} m in {:.2f} s, preshape {:.0f}% from the {}",
      options.grasp, plan.object.empty() ? "no object" : plan.object, plan.grasp_t_s,
      plan.path_samples, plan.fit.num_control_points, plan.fit.max_error_m,
      plan.trajectory.length_m, plan.trajectory.duration_s, 100 * options.preshape_fraction,
      plan.barrett_source);
  return plan;
}

Json PregraspPlanToJson(const PregraspPlan& plan) {
  Json j;
  j["format"] = "pbdvr pregrasp plan";
  j["space"] = "cartesian";
  j["subject"] = plan.subject;
  j["grasp"] = {{"t_s", plan.grasp_t_s},
                {"object", plan.object},
                {"label", plan.label ? Json(plan.label) : Json(nullptr)}};
  j["fit"] = {{"control_points", plan.fit.num_control_points},
              {"max_error_m", plan.fit.max_error_m},
              {"rms_error_m", plan.fit.rms_error_m},
              {"path_samples", plan.path_samples},
              {"tolerance_met", plan.status == PregraspPlan::Status::kOk}};
  j["trajectory"] = traj::TrajectoryToJson(plan.trajectory);
  Json q = Json::array();
  for (size_t i = 0; i < plan.orientations.size(); ++i) {
    const auto& o = plan.orientations[i];
    q.push_back({{"t", plan.trajectory.waypoints[i].t_s}, {"q", {o.w(), o.x(), o.y(), o.z()}}});
  }
  j["orientations"] = q;
  j["barrett"] = {{"dofs", BarrettDofNames()},
                  {"label", plan.barrett_label ? Json(plan.barrett_label) : Json(nullptr)},
                  {"source", plan.barrett_source},
                  {"grasp_rad", plan.grasp_rad},
                  {"preshape_rad", plan.preshape_rad},
                  {"preshape_distal_rad", plan.preshape_distal_rad}};
  j["arm"] = nullptr;  // joint trajectory from IK: the robot module
  return j;
}

std::string PregraspPlanCsv(const PregraspPlan& plan) {
  std::ostringstream out;
  CsvWriter w(out);
  w.Row({"t", "x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz"});
  for (size_t i = 0; i < plan.trajectory.waypoints.size(); ++i) {
    const auto& p = plan.trajectory.waypoints[i];
    const auto& q = plan.orientations[i];
    w << p.t_s << p.position_m.x() << p.position_m.y() << p.position_m.z() << p.velocity_m_s.x()
      << p.velocity_m_s.y() << p.velocity_m_s.z() << q.w() << q.x() << q.y() << q.z();
    w.End();
  }
  return out.str();
}

std::string_view ToString(PregraspPlan::Status status) {
  switch (status) {
    case PregraspPlan::Status::kOk:
      return "ok";
    case PregraspPlan::Status::kToleranceNotMet:
      return "tolerance_not_met";
  }
  return {};
}

}  // namespace pbdvr::grasp
