#include "pbdvr/robot/kinematics.h"

#include <cmath>

#include "pbdvr/core/options.h"
#include "pbdvr/core/random.h"

namespace pbdvr::robot {
namespace {

Eigen::Isometry3d DhTransform(const Joint& j, double q) {
  const double theta = j.prismatic ? j.offset : q + j.offset;
  const double d = j.prismatic ? q + j.offset + j.d_m : j.d_m;
  // Rz(theta) Tz(d) Tx(a) Rx(alpha): translate along z, then along the rotated x.
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(0, 0, d) + t.linear() * Eigen::Vector3d(j.a_m, 0, 0);
  t.linear() =
      t.linear() * Eigen::AngleAxisd(j.alpha_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return t;
}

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
    t = t * DhTransform(model.joints[i], q[static_cast<Eigen::Index>(i)]);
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
    // Joint i moves about / along the z axis of link frame i (frames[i]).
    const Eigen::Vector3d z = frames[static_cast<size_t>(i)].linear().col(2);
    const Eigen::Vector3d p = frames[static_cast<size_t>(i)].translation();
    if (model.joints[static_cast<size_t>(i)].prismatic) {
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
  r.Add(s, "random_seed", &random_seed, "seed of the restarts");
}

IkResult SolveIk(const RobotModel& model, const Eigen::Isometry3d& target,
                 const Eigen::VectorXd& seed, const IkOptions& o, bool position_only) {
  const Eigen::VectorXd lower = model.Lower(), upper = model.Upper();
  Rng rng(o.random_seed);
  IkResult best;
  double best_cost = std::numeric_limits<double>::infinity();
  const int rows = position_only ? 3 : 6;
  for (int start = 0; start <= o.restarts; ++start) {
    Eigen::VectorXd q = seed;
    if (start > 0) {
      for (int i = 0; i < model.dof(); ++i) q[i] = rng.Uniform(lower[i], upper[i]);
    }
    q = q.cwiseMax(lower).cwiseMin(upper);
    IkResult r;
    for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
      const Eigen::Matrix<double, 6, 1> e = PoseError(ForwardKinematics(model, q), target);
      r.position_error_m = e.head<3>().norm();
      r.orientation_error_rad = position_only ? 0.0 : e.tail<3>().norm();
      if (r.position_error_m < o.position_tolerance_m &&
          r.orientation_error_rad < o.orientation_tolerance_rad) {
        r.converged = true;
        break;
      }
      Eigen::MatrixXd jac = Jacobian(model, q).topRows(rows);
      Eigen::VectorXd err = e.head(rows);
      if (!position_only) {
        jac.bottomRows(3) *= o.orientation_weight_m;
        err.tail(3) *= o.orientation_weight_m;
      }
      const Eigen::MatrixXd jjt =
          jac * jac.transpose() + o.damping * o.damping * Eigen::MatrixXd::Identity(rows, rows);
      Eigen::VectorXd dq = jac.transpose() * jjt.ldlt().solve(err);
      const double step = dq.lpNorm<Eigen::Infinity>();
      if (step > 0.3) dq *= 0.3 / step;  // keep steps small: the linearisation holds locally
      q = (q + dq).cwiseMax(lower).cwiseMin(upper);
    }
    r.q = q;
    const double cost = r.position_error_m + o.orientation_weight_m * r.orientation_error_rad;
    if (r.converged) return r;
    if (cost < best_cost) {
      best_cost = cost;
      best = r;
    }
  }
  return best;
}

}  // namespace pbdvr::robot
