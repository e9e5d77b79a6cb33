#include "pbdvr/export/controller_programs.h"

#include <fmt/format.h>
#include <cmath>
#include <memory>
#include <vector>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::exporter {
namespace {

// Shortest text that reads back as the same double.
std::string Num(double v) { return fmt::format("{}", v); }

std::string List(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Num(v[i]);
  return s + "]";
}

void CheckShape(const robot::RobotModel& model, const JointTrajectoryData& tr) {
  if (tr.t_s.size() != tr.q.size())
    Fail("joint trajectory: {} times for {} joint vectors", tr.t_s.size(), tr.q.size());
  if (tr.t_s.size() < 2) Fail("joint trajectory: needs at least 2 waypoints");
  if (static_cast<int>(tr.joint_names.size()) != model.dof()) {
    Fail("joint trajectory has {} joints, {} has {}", tr.joint_names.size(), model.name,
         model.dof());
  }
  for (std::size_t i = 0; i < tr.q.size(); ++i) {
    if (tr.q[i].size() != tr.joint_names.size())
      Fail("waypoint {}: {} joint values", i, tr.q[i].size());
    for (double v : tr.q[i]) {
      if (!std::isfinite(v)) Fail("waypoint {}: a joint value is not finite", i);
    }
    if (i > 0 && !(tr.t_s[i] > tr.t_s[i - 1])) Fail("waypoint {}: time does not increase", i);
  }
}

}  // namespace

ControllerFormat ControllerFormatFromString(const std::string& name) {
  if (name == "ros2-yaml") return ControllerFormat::kRos2Yaml;
  if (name == "urscript") return ControllerFormat::kUrScript;
  if (name == "csv-joints") return ControllerFormat::kCsvJoints;
  Fail("unknown controller format '{}' (ros2-yaml, urscript, csv-joints)", name);
}

std::string ToString(ControllerFormat f) {
  switch (f) {
    case ControllerFormat::kRos2Yaml:
      return "ros2-yaml";
    case ControllerFormat::kUrScript:
      return "urscript";
    case ControllerFormat::kCsvJoints:
      return "csv-joints";
  }
  return "?";
}

std::string ControllerProgramPath(const std::string& json, ControllerFormat f) {
  std::string stem = json;
  if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".json") == 0)
    stem.resize(stem.size() - 5);
  switch (f) {
    case ControllerFormat::kRos2Yaml:
      return stem + "_ros2.yaml";
    case ControllerFormat::kUrScript:
      return stem + ".script";
    case ControllerFormat::kCsvJoints:
      return stem + "_joints.csv";
  }
  return stem;
}

std::string ControllerExportOptions::Check() const {
  if (!(default_max_accel_rad_s2 > 0))
    return "controller.default_max_accel_rad_s2 must be positive";
  if (!(limit_margin > 0 && limit_margin <= 1)) return "controller.limit_margin must be in (0, 1]";
  if (!(ur_lookahead_s >= 0.03 && ur_lookahead_s <= 0.2))
    return "controller.ur_lookahead_s must be in 0.03..0.2";
  if (!(ur_gain >= 100 && ur_gain <= 2000)) return "controller.ur_gain must be in 100..2000";
  if (!(ur_start_speed_rad_s > 0) || !(ur_start_accel_rad_s2 > 0))
    return "controller.ur_start_* must be positive";
  return {};
}

void ControllerExportOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "default_max_accel_rad_s2", &default_max_accel_rad_s2,
        "joint acceleration limit for joints whose model gives none (rad/s^2)");
  r.Add(s, "limit_margin", &limit_margin, "fraction of the model's limits the checks allow");
  r.Add(s, "ur_lookahead_s", &ur_lookahead_s, "URScript servoj lookahead_time (s)");
  r.Add(s, "ur_gain", &ur_gain, "URScript servoj gain");
  r.Add(s, "ur_start_speed_rad_s", &ur_start_speed_rad_s,
        "URScript movej speed to the start (rad/s)");
  r.Add(s, "ur_start_accel_rad_s2", &ur_start_accel_rad_s2,
        "URScript movej acceleration to the start (rad/s^2)");
  r.Add(s, "ros2_frame_id", &ros2_frame_id, "header.frame_id of the ROS 2 JointTrajectory YAML");
}

JointTrajectoryCheck CheckJointTrajectory(const ControllerExportOptions& o,
                                          const robot::RobotModel& model,
                                          const JointTrajectoryData& tr) {
  CheckShape(model, tr);
  JointTrajectoryCheck c;
  const std::size_t n = tr.q.size();
  for (int j = 0; j < model.dof(); ++j) {
    const robot::Joint& joint = model.joints[static_cast<std::size_t>(j)];
    const double vmax = joint.max_velocity * o.limit_margin;
    const double amax =
        (joint.max_acceleration > 0 ? joint.max_acceleration : o.default_max_accel_rad_s2) *
        o.limit_margin;
    double v_prev = 0;  // the trajectory starts and ends at rest
    for (std::size_t i = 0; i < n; ++i) {
      const double q = tr.q[i][static_cast<std::size_t>(j)];
      if (q < joint.lower - 1e-9 || q > joint.upper + 1e-9) {
        Fail("waypoint {} (t = {:.3f} s): joint {} at {:.4f} is outside [{:.4f}, {:.4f}]", i,
             tr.t_s[i], joint.name, q, joint.lower, joint.upper);
      }
      // Speeds on each segment, accelerations between segment midpoints (and from and to rest).
      const bool last = i + 1 == n;
      const double dt = last ? 0 : tr.t_s[i + 1] - tr.t_s[i];
      const double v = last ? 0 : (tr.q[i + 1][static_cast<std::size_t>(j)] - q) / dt;
      const double half = 0.5 * ((i > 0 ? tr.t_s[i] - tr.t_s[i - 1] : 0) + dt);
      const double a = (v - v_prev) / half;
      c.peak_speed_ratio = std::max(c.peak_speed_ratio, std::abs(v) / joint.max_velocity);
      c.peak_accel_ratio = std::max(c.peak_accel_ratio, std::abs(a) / (amax / o.limit_margin));
      if (std::abs(v) > vmax) {
        Fail("waypoint {} (t = {:.3f} s): joint {} moves at {:.3f}, over its limit {:.3f} per s", i,
             tr.t_s[i], joint.name, std::abs(v), vmax);
      }
      if (std::abs(a) > amax) {
        Fail(
            "waypoint {} (t = {:.3f} s): joint {} accelerates at {:.3f}, over its limit {:.3f} per "
            "s^2",
            i, tr.t_s[i], joint.name, std::abs(a), amax);
      }
      v_prev = v;
    }
  }
  c.summary = fmt::format(
      "{} waypoints within {}'s limits: peak speed {:.0f}%, peak acceleration {:.0f}% of the limit",
      n, model.name, 100 * c.peak_speed_ratio, 100 * c.peak_accel_ratio);
  return c;
}

std::string Ros2JointTrajectoryYaml(const ControllerExportOptions& o,
                                    const JointTrajectoryData& tr) {
  std::string y = fmt::format(
      "# trajectory_msgs/msg/JointTrajectory written by pbdvr; publish with\n"
      "#   ros2 topic pub --once /joint_trajectory trajectory_msgs/msg/JointTrajectory \"$(cat "
      "FILE)\"\n"
      "# or send it as the `trajectory` of a control_msgs/action/FollowJointTrajectory goal.\n"
      "header:\n  stamp: {{sec: 0, nanosec: 0}}\n  frame_id: {}\njoint_names: [",
      o.ros2_frame_id);
  for (std::size_t i = 0; i < tr.joint_names.size(); ++i) y += (i ? ", " : "") + tr.joint_names[i];
  y += "]\npoints:\n";
  const std::size_t n = tr.q.size();
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> v(tr.joint_names.size(), 0.0);
    if (i > 0 && i + 1 < n) {  // central differences; at rest at both ends
      for (std::size_t j = 0; j < v.size(); ++j)
        v[j] = (tr.q[i + 1][j] - tr.q[i - 1][j]) / (tr.t_s[i + 1] - tr.t_s[i - 1]);
    }
    const auto ns = static_cast<int64_t>(std::llround(tr.t_s[i] * 1e9));
    y += fmt::format(
        "  - positions: {}\n    velocities: {}\n    time_from_start: {{sec: {}, nanosec: {}}}\n",
        List(tr.q[i]), List(v), ns / 1'000'000'000, ns % 1'000'000'000);
  }
  return y;
}

std::string UrScriptProgram(const ControllerExportOptions& o, const std::string& robot,
                            const JointTrajectoryData& tr) {
  std::string s = fmt::format(
      "# URScript written by pbdvr for {}: {} waypoints over {} s.\n"
      "# movej to the first waypoint, then one servoj per waypoint for the time to the next.\n"
      "def pbdvr_trajectory():\n  movej({}, a={}, v={})\n",
      robot, tr.q.size(), Num(tr.t_s.back() - tr.t_s.front()), List(tr.q.front()),
      Num(o.ur_start_accel_rad_s2), Num(o.ur_start_speed_rad_s));
  for (std::size_t i = 1; i < tr.q.size(); ++i) {
    s += fmt::format("  servoj({}, t={}, lookahead_time={}, gain={})\n", List(tr.q[i]),
                     Num(tr.t_s[i] - tr.t_s[i - 1]), Num(o.ur_lookahead_s), Num(o.ur_gain));
  }
  s += "  stopj(2.0)\nend\npbdvr_trajectory()\n";
  return s;
}

std::string JointsCsv(const JointTrajectoryData& tr) {
  std::string s = "t";
  // Appended, not "," + x: GCC 12 reports a false out-of-bounds memcpy in that operator+.
  for (const auto& n : tr.joint_names) s.append(",").append(n);
  s += "\n";
  for (std::size_t i = 0; i < tr.q.size(); ++i) {
    s += Num(tr.t_s[i]);
    for (double v : tr.q[i]) s.append(",").append(Num(v));
    s += "\n";
  }
  return s;
}

JointTrajectoryData FromSimulation(const robot::RobotModel& model,
                                   const robot::SimulationResult& sim) {
  JointTrajectoryData jt;
  for (const auto& j : model.joints) jt.joint_names.push_back(j.name);
  jt.t_s = sim.t_s;
  for (const auto& q : sim.q) jt.q.emplace_back(q.data(), q.data() + q.size());
  return jt;
}

JointTrajectoryCheck WriteControllerPrograms(const std::vector<ControllerFormat>& formats,
                                             const ControllerExportOptions& options,
                                             const robot::RobotModel& model,
                                             const robot::SimulationResult& sim,
                                             const std::string& trajectory_json) {
  if (formats.empty()) return {};
  if (!sim.passed) {
    Fail("{} cannot follow the trajectory ({}): no controller program written", model.name,
         sim.failing_step);
  }
  const JointTrajectoryData jt = FromSimulation(model, sim);
  const JointTrajectoryCheck check = CheckJointTrajectory(options, model, jt);
  // All files are made before any is committed, so that a failure part-way leaves none.
  std::vector<std::unique_ptr<AtomicFile>> files;
  for (const ControllerFormat f : formats) {
    files.push_back(std::make_unique<AtomicFile>(ControllerProgramPath(trajectory_json, f)));
    switch (f) {
      case ControllerFormat::kRos2Yaml:
        files.back()->stream() << Ros2JointTrajectoryYaml(options, jt);
        break;
      case ControllerFormat::kUrScript:
        files.back()->stream() << UrScriptProgram(options, model.name, jt);
        break;
      case ControllerFormat::kCsvJoints:
        files.back()->stream() << JointsCsv(jt);
        break;
    }
  }
  for (auto& f : files) f->Commit();
  return check;
}

}  // namespace pbdvr::exporter
