#pragma once
// Joint trajectories as programs a robot controller runs: a ROS 2 trajectory_msgs/JointTrajectory
// in YAML (for `ros2 topic pub` or, under a `trajectory:` key, a FollowJointTrajectory goal), a
// URScript program for Universal Robots arms (movej to the start, then servoj along the
// trajectory's times), and a plain t,q CSV. Every program is checked against the robot model's
// joint limits, speeds and accelerations before a byte is written.

#include <string>
#include <vector>

#include "pbdvr/robot/arm/model.h"
#include "pbdvr/robot/sim/simulate.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::exporter {

enum class ControllerFormat { kRos2Yaml, kUrScript, kCsvJoints };
ControllerFormat ControllerFormatFromString(
    const std::string& name);  // ros2-yaml, urscript, csv-joints
std::string ToString(ControllerFormat f);
// File name of format `f` for the trajectory written to `trajectory_json` (x.json -> x_ros2.yaml,
// x.script, x_joints.csv).
std::string ControllerProgramPath(const std::string& trajectory_json, ControllerFormat f);

struct JointTrajectoryData {
  std::vector<std::string> joint_names;
  std::vector<double> t_s;             // strictly increasing, from 0
  std::vector<std::vector<double>> q;  // one vector per time, rad (m for prismatic joints)
};

struct ControllerExportOptions {
  double default_max_accel_rad_s2 = 10.0;  // joints whose model gives no acceleration limit
  double limit_margin = 1.0;               // checks use limit * margin (1: the model's own limits)
  double ur_lookahead_s = 0.1;             // servoj lookahead_time (UR range 0.03..0.2 s)
  double ur_gain = 300;                    // servoj gain (UR range 100..2000)
  double ur_start_speed_rad_s = 0.5;       // movej to the first waypoint
  double ur_start_accel_rad_s2 = 1.0;
  std::string ros2_frame_id = "base_link";  // header.frame_id of the YAML

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section = "controller");
};

struct JointTrajectoryCheck {
  double peak_speed_ratio = 0;  // largest |q'| / max_velocity over joints and samples
  double peak_accel_ratio = 0;  // largest |q''| / max_acceleration
  std::string summary;
};

// Throws a pbdvr::Error naming the waypoint, the joint and the limit when one is exceeded (or
// when the data does not fit the model: joint count, times not increasing).
JointTrajectoryCheck CheckJointTrajectory(const ControllerExportOptions& options,
                                          const robot::RobotModel& model,
                                          const JointTrajectoryData& trajectory);

std::string Ros2JointTrajectoryYaml(const ControllerExportOptions& options,
                                    const JointTrajectoryData& trajectory);
std::string UrScriptProgram(const ControllerExportOptions& options, const std::string& robot,
                            const JointTrajectoryData& trajectory);
std::string JointsCsv(const JointTrajectoryData& trajectory);

// The joint trajectory a simulation computed, with the model's joint names.
JointTrajectoryData FromSimulation(const robot::RobotModel& model,
                                   const robot::SimulationResult& sim);

// Writes the program of every format in `formats` beside `trajectory_json`
// (ControllerProgramPath), each atomically and only after the simulation passed and the whole
// trajectory passed CheckJointTrajectory: a failure leaves no program at all. Returns the check
// (an empty summary when `formats` is empty).
JointTrajectoryCheck WriteControllerPrograms(const std::vector<ControllerFormat>& formats,
                                             const ControllerExportOptions& options,
                                             const robot::RobotModel& model,
                                             const robot::SimulationResult& sim,
                                             const std::string& trajectory_json);

}  // namespace pbdvr::exporter
