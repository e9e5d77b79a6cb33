#include "pbdvr/robot/arm/ik_trajectory.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::robot {

std::string IkTrajectoryOptions::Check() const {
  if (!(max_joint_step_rad > 0)) return "max_joint_step_rad must be positive";
  return ik.Check();
}

void IkTrajectoryOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "max_joint_step_rad", &max_joint_step_rad,
        "a joint moving more than this between neighbouring waypoints is a flip, rad");
  r.Add(s, "position_only", &position_only, "ignore the waypoints' orientations");
  ik.Describe(r, s);
}

namespace {

// A valid seed for the model, finite waypoints and, when given, one increasing time each.
void CheckIkTrajectoryInput(const RobotModel& model, const std::vector<Eigen::Isometry3d>& targets,
                            const Eigen::VectorXd& seed, const IkTrajectoryOptions& o,
                            const std::vector<double>& t_s) {
  if (const std::string e = o.Check(); !e.empty()) Fail("IK trajectory: {}", e);
  if (seed.size() != model.dof()) {
    Fail("IK trajectory: seed has {} joints, {} has {}", seed.size(), model.name, model.dof());
  }
  if (!seed.allFinite()) Fail("IK trajectory: seed is not finite");
  if (!t_s.empty() && t_s.size() != targets.size()) {
    Fail("IK trajectory: {} times for {} waypoints", t_s.size(), targets.size());
  }
  for (size_t k = 0; k < targets.size(); ++k) {
    if (!targets[k].matrix().allFinite()) Fail("IK trajectory: waypoint {} is not finite", k);
    if (!t_s.empty()) {
      if (!std::isfinite(t_s[k])) Fail("IK trajectory: waypoint {}: time is not finite", k);
      if (k > 0 && !(t_s[k] > t_s[k - 1])) {
        Fail("IK trajectory: waypoint {}: time {} s is not after {} s", k, t_s[k], t_s[k - 1]);
      }
    }
  }
}

}  // namespace

IkTrajectoryResult SolveIkTrajectory(const RobotModel& model,
                                     const std::vector<Eigen::Isometry3d>& targets,
                                     const Eigen::VectorXd& seed, const IkTrajectoryOptions& o,
                                     const std::vector<double>& t_s) {
  CheckIkTrajectoryInput(model, targets, seed, o, t_s);
  IkTrajectoryResult r;
  const Eigen::VectorXd vmax = model.MaxVelocity();
  Eigen::VectorXd previous = seed;
  IkOptions local = o.ik;
  local.restarts = 0;  // first try: stay on the branch of the previous waypoint
  // Self-motion between neighbours stays well below a flip: the redundancy is resolved
  // gradually along the path instead of jumping to another arm posture at one waypoint.
  local.null_space_max_motion_rad =
      std::min(o.ik.null_space_max_motion_rad, 0.25 * o.max_joint_step_rad);
  for (size_t k = 0; k < targets.size(); ++k) {
    local.random_seed = o.ik.random_seed + k;
    IkResult sol = SolveIk(model, targets[k], previous, local, o.position_only);
    if (!sol.converged && o.ik.restarts > 0) {
      IkOptions wide = local;
      wide.restarts = o.ik.restarts;
      const IkResult again = SolveIk(model, targets[k], previous, wide, o.position_only);
      if (again.converged || again.position_error_m < sol.position_error_m) sol = again;
    }
    r.converged.push_back(sol.converged);
    if (!sol.converged) r.unreachable.push_back(k);
    r.max_position_error_m = std::max(r.max_position_error_m, sol.position_error_m);
    if (k > 0) {
      const Eigen::VectorXd dq = (sol.q - r.q.back()).cwiseAbs();
      const double step = dq.maxCoeff();
      r.max_joint_step_rad = std::max(r.max_joint_step_rad, step);
      if (step > o.max_joint_step_rad) r.flips.push_back(k);
      if (!t_s.empty()) {
        const double dt = t_s[k] - t_s[k - 1];
        if (((dq / dt).array() > vmax.array() * (1 + 1e-9)).any()) r.too_fast.push_back(k);
      }
    }
    r.q.push_back(sol.q);
    if (sol.converged) previous = sol.q;
  }
  r.summary = fmt::format(
      "{}: {} waypoints, {} unreachable, {} joint flips (> {:.3g} rad), {} too fast; largest joint "
      "step {:.4g} rad, largest position error {:.3g} m",
      model.name, targets.size(), r.unreachable.size(), r.flips.size(), o.max_joint_step_rad,
      r.too_fast.size(), r.max_joint_step_rad, r.max_position_error_m);
  return r;
}

}  // namespace pbdvr::robot
