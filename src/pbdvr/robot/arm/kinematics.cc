#include "pbdvr/robot/arm/kinematics.h"

#include <cmath>
#include <optional>

#include "pbdvr/core/options.h"
#include "pbdvr/core/random.h"

namespace pbdvr::robot {
namespace {

// Pose error (position, rotation vector) from `current` to `target`, in the base frame.
Eigen::Matrix<double, 6, 1> PoseError(const Eigen::Isometry3d& current,
                                      const Eigen::Isometry3d& target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.axis() * aa.angle();
  return e;
}

}  // namespace

std::vector<Eigen::Isometry3d> LinkFrames(const RobotModel& model, const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> frames;
  frames.reserve(model.joints.size() + 2);
  Eigen::Isometry3d t = model.base_from_link0;
  frames.push_back(t);
  for (size_t i = 0; i < model.joints.size(); ++i) {
    t = t * model.joints[i].Transform(q[static_cast<Eigen::Index>(i)]);
    frames.push_back(t);
  }
  frames.push_back(t * model.flange_from_tool);
  return frames;
}

Eigen::Isometry3d ForwardKinematics(const RobotModel& model, const Eigen::VectorXd& q) {
  return LinkFrames(model, q).back();
}

Eigen::MatrixXd Jacobian(const RobotModel& model, const Eigen::VectorXd& q) {
  const auto frames = LinkFrames(model, q);
  const Eigen::Vector3d p_tool = frames.back().translation();
  Eigen::MatrixXd jac(6, model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    // Joint i moves about / along its axis in its origin frame, which sits on link frame i.
    const Joint& joint = model.joints[static_cast<size_t>(i)];
    const Eigen::Isometry3d base_from_origin =
        frames[static_cast<size_t>(i)] * joint.parent_from_origin;
    const Eigen::Vector3d z = base_from_origin.linear() * joint.axis;
    const Eigen::Vector3d p = base_from_origin.translation();
    if (joint.prismatic) {
      jac.col(i) << z, Eigen::Vector3d::Zero();
    } else {
      jac.col(i) << z.cross(p_tool - p), z;
    }
  }
  return jac;
}

std::string IkOptions::Check() const {
  if (!(position_tolerance_m > 0) || !(orientation_tolerance_rad > 0)) {
    return "IK tolerances must be positive";
  }
  if (!(damping >= 0)) return "IK damping must not be negative";
  if (!(null_space_gain >= 0 && null_space_gain <= 1))
    return "IK null_space_gain must be in [0, 1]";
  if (!(null_space_max_motion_rad >= 0)) return "IK null_space_max_motion_rad must not be negative";
  if (!(null_space_step_tolerance_rad > 0))
    return "IK null_space_step_tolerance_rad must be positive";
  if (max_iterations < 1 || restarts < 0) return "IK iterations must be >= 1, restarts >= 0";
  return {};
}

void IkOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "position_tolerance_m", &position_tolerance_m, "IK position tolerance, m");
  r.Add(s, "orientation_tolerance_rad", &orientation_tolerance_rad,
        "IK orientation tolerance, rad");
  r.Add(s, "orientation_weight_m", &orientation_weight_m, "metres per radian in the IK error");
  r.Add(s, "damping", &damping, "damped least squares lambda");
  r.Add(s, "max_iterations", &max_iterations, "IK iterations per start");
  r.Add(s, "restarts", &restarts, "random restarts when the seed does not converge");
  r.Add(s, "null_space_gain", &null_space_gain,
        "redundant arms: fraction of the way to the preferred posture per step (0: off)");
  r.Add(s, "null_space_towards_seed", &null_space_towards_seed,
        "redundant arms: prefer the seed posture instead of mid-range");
  r.Add(s, "null_space_step_tolerance_rad", &null_space_step_tolerance_rad,
        "redundant arms: stop when the null-space step is below this, rad");
  r.Add(s, "null_space_max_motion_rad", &null_space_max_motion_rad,
        "redundant arms: total null-space motion per solve, rad");
  r.Add(s, "random_seed", &random_seed, "seed of the restarts");
}

Eigen::MatrixXd NullSpaceProjector(const Eigen::MatrixXd& jacobian) {
  const Eigen::Index n = jacobian.cols();
  const Eigen::MatrixXd pinv = jacobian.completeOrthogonalDecomposition().pseudoInverse();
  return Eigen::MatrixXd::Identity(n, n) - pinv * jacobian;
}

namespace {

// A model's joint limits and mid-range, shared by every start of one solve.
struct JointRange {
  Eigen::VectorXd lower, upper, mid, half_range;
};

// The damped least squares step towards the target from the tool pose error e at q; *jac is
// the task Jacobian (orientation rows weighted) for the null-space step.
Eigen::VectorXd TaskStep(const RobotModel& model, const Eigen::VectorXd& q,
                         const Eigen::Matrix<double, 6, 1>& e, const IkOptions& o,
                         bool position_only, Eigen::MatrixXd* jac) {
  const int rows = position_only ? 3 : 6;
  *jac = Jacobian(model, q).topRows(rows);
  Eigen::VectorXd err = e.head(rows);
  if (!position_only) {
    jac->bottomRows(3) *= o.orientation_weight_m;
    err.tail(3) *= o.orientation_weight_m;
  }
  const Eigen::MatrixXd jjt =
      *jac * jac->transpose() + o.damping * o.damping * Eigen::MatrixXd::Identity(rows, rows);
  return jac->transpose() * jjt.ldlt().solve(err);
}

// A step towards the preferred posture, projected so that to first order it moves no part of
// the tool pose. Towards mid-range it is the gradient of sum 1 / (1 - d_i^2), d_i = (q_i -
// mid_i) / half_range_i, scaled to gain x (mid - q) near mid-range: it grows without bound at a
// limit, so a joint about to hit its limit gets the null space first. None when the task is
// met and the step is negligible or the motion budget spent: the solve stops.
std::optional<Eigen::VectorXd> NullSpaceStep(const IkOptions& o, const Eigen::MatrixXd& jac,
                                             const Eigen::VectorXd& q,
                                             const Eigen::VectorXd& preferred,
                                             const JointRange& range, bool task_ok,
                                             double* null_motion) {
  Eigen::VectorXd z = o.null_space_gain * (preferred - q);
  if (!o.null_space_towards_seed) {
    for (int i = 0; i < static_cast<int>(q.size()); ++i) {
      const double d = (q[i] - range.mid[i]) / range.half_range[i];
      z[i] /= std::max(1e-2, (1 - d * d) * (1 - d * d));
    }
  }
  Eigen::VectorXd dq_null = NullSpaceProjector(jac) * z;
  const double size = dq_null.lpNorm<Eigen::Infinity>();
  if (task_ok &&
      (size < o.null_space_step_tolerance_rad || *null_motion >= o.null_space_max_motion_rad)) {
    return std::nullopt;
  }
  if (*null_motion + size > o.null_space_max_motion_rad) {
    dq_null *= std::max(0.0, o.null_space_max_motion_rad - *null_motion) / size;
  }
  *null_motion += dq_null.lpNorm<Eigen::Infinity>();
  return dq_null;
}

// Damped least squares iterations from the start posture q (clamped to the limits).
IkResult SolveFromStart(const RobotModel& model, const Eigen::Isometry3d& target, Eigen::VectorXd q,
                        const JointRange& range, const IkOptions& o, bool position_only,
                        bool use_null_space) {
  q = q.cwiseMax(range.lower).cwiseMin(range.upper);
  const Eigen::VectorXd preferred = o.null_space_towards_seed ? q : range.mid;
  IkResult r;
  bool task_ok = false;
  // The last iterate that met the tolerances: null-space steps are exact only to first order,
  // so a later one may drift just outside them.
  std::optional<IkResult> last_ok;
  double null_motion = 0.0;  // summed null-space steps (inf-norm), bounded by the budget
  for (r.iterations = 0;; ++r.iterations) {
    const Eigen::Matrix<double, 6, 1> e = PoseError(ForwardKinematics(model, q), target);
    r.position_error_m = e.head<3>().norm();
    r.orientation_error_rad = position_only ? 0.0 : e.tail<3>().norm();
    task_ok = r.position_error_m < o.position_tolerance_m &&
              r.orientation_error_rad < o.orientation_tolerance_rad;
    if (task_ok) {
      last_ok = r;
      last_ok->q = q;
    }
    if (r.iterations >= o.max_iterations) break;
    if (task_ok && !use_null_space) break;
    Eigen::MatrixXd jac;
    Eigen::VectorXd dq = TaskStep(model, q, e, o, position_only, &jac);
    if (use_null_space) {
      const std::optional<Eigen::VectorXd> dq_null =
          NullSpaceStep(o, jac, q, preferred, range, task_ok, &null_motion);
      if (!dq_null) break;
      dq += *dq_null;
    }
    const double step = dq.lpNorm<Eigen::Infinity>();
    if (step > 0.3) dq *= 0.3 / step;  // keep steps small: the linearisation holds locally
    q = (q + dq).cwiseMax(range.lower).cwiseMin(range.upper);
  }
  r.converged = task_ok;
  r.q = q;
  if (!task_ok && last_ok) {
    r = *last_ok;
    r.converged = true;
  }
  return r;
}

}  // namespace

IkResult SolveIk(const RobotModel& model, const Eigen::Isometry3d& target,
                 const Eigen::VectorXd& seed, const IkOptions& o, bool position_only) {
  JointRange range;
  range.lower = model.Lower();
  range.upper = model.Upper();
  range.mid = 0.5 * (range.lower + range.upper);
  range.half_range = 0.5 * (range.upper - range.lower);
  Rng rng(o.random_seed);
  IkResult best;
  double best_cost = std::numeric_limits<double>::infinity();
  const int rows = position_only ? 3 : 6;
  // Only a redundant task has a null space; for a square one the projector is zero up to
  // round-off and would only add noise.
  const bool use_null_space = o.null_space_gain > 0 && model.dof() > rows;
  for (int start = 0; start <= o.restarts; ++start) {
    Eigen::VectorXd q = seed;
    if (start > 0) {
      for (int i = 0; i < model.dof(); ++i) q[i] = rng.Uniform(range.lower[i], range.upper[i]);
    }
    IkResult r = SolveFromStart(model, target, q, range, o, position_only, use_null_space);
    const double cost = r.position_error_m + o.orientation_weight_m * r.orientation_error_rad;
    if (r.converged) return r;
    if (cost < best_cost) {
      best_cost = cost;
      best = r;
    }
  }
  return best;
}

Eigen::Quaterniond ToolDown() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
}

Eigen::Isometry3d ToolDownPose(const Eigen::Vector3d& p, double yaw_rad) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() =
      (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * ToolDown()).toRotationMatrix();
  t.translation() = p;
  return t;
}

}  // namespace pbdvr::robot
