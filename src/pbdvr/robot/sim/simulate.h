#pragma once
// The preview before execution (thesis 3.1.4, 4.4): a robot follows a Cartesian trajectory by
// inverse kinematics, waypoint by waypoint from the previous solution, and every waypoint is
// checked for reachability, joint limits, joint velocity and collisions of the arm's links
// (capsules) with the scene. A verdict per waypoint and an overall pass/fail.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/core/json.h"
#include "pbdvr/robot/arm/kinematics.h"
#include "pbdvr/robot/arm/model.h"

namespace pbdvr::scene {
struct Scene;
}

namespace pbdvr::robot {

struct TimedPose {
  double t_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // world frame
  std::optional<Eigen::Quaterniond> orientation;         // world_from_tool; none: down
};

struct SimulateOptions {
  double base_x_m = 0.0;  // world_from_base translation
  double base_y_m = 0.0;
  double base_z_m = 0.0;
  double base_yaw_deg = 0.0;  // world_from_base rotation about z
  bool check_collisions = true;
  double collision_margin_m = 0.005;  // links closer than this to an object collide
  // Trajectories: the gripper parts (not the arm's links) may touch the table, which the
  // carried object leaves from and lands on. Task programs decide per task instead.
  bool gripper_may_touch_table = true;
  IkOptions ik;
  std::string Check() const;
  void Describe(OptionRegistry& r, std::string_view section);
  Eigen::Isometry3d WorldFromBase() const;
};

struct StepVerdict {
  size_t index = 0;
  double t_s = 0.0;
  bool reachable = true;
  bool within_limits = true;
  bool velocity_ok = true;
  bool collision_free = true;
  std::string problem;  // empty when the step passes
  bool passed() const { return problem.empty(); }
};

struct SimulationResult {
  bool passed = true;
  std::string failing_step;  // first failing waypoint, named with its index and time
  std::vector<double> t_s;
  std::vector<Eigen::VectorXd> q;  // one joint vector per waypoint
  std::vector<StepVerdict> steps;
  double max_position_error_m = 0.0;
  std::string summary;  // one line
};

// What the collision query may ignore: objects by name for every robot part, and objects the
// gripper parts alone may touch (the object being grasped and the surfaces under it). Gripper
// parts are the capsules that are not arm links ("link 1".."link dof"): the tool segment
// between flange and tool frame, the palm and the fingers.
struct CollisionExemptions {
  std::vector<std::string> ignore;          // for every part (the carried object, say)
  std::vector<std::string> gripper_ignore;  // for gripper parts only
};

// The first of the robot's capsules at q closer than `margin_m` to a scene object (links on
// the pedestal may touch the table), named with part, object and distance; nullopt when clear.
std::optional<std::string> FindArmCollision(const RobotModel& model,
                                            const Eigen::Isometry3d& world_from_base,
                                            const Eigen::VectorXd& q, const scene::Scene& scene,
                                            double margin_m,
                                            const CollisionExemptions& exemptions = {});
// Smallest signed distance of the robot's capsules at q to the scene (same exemptions;
// +infinity for an empty scene).
double ArmClearance(const RobotModel& model, const Eigen::Isometry3d& world_from_base,
                    const Eigen::VectorXd& q, const scene::Scene& scene,
                    const CollisionExemptions& exemptions = {});

// ToolDown() and ToolDownPose(), the orientation of position-only waypoints: kinematics.h.

SimulationResult SimulateTrajectory(const SimulateOptions& options, const RobotModel& model,
                                    const std::vector<TimedPose>& waypoints,
                                    const scene::Scene* scene);

// Waypoints of a robot-ready trajectory JSON (traj/trajectory_export.h: "waypoints" with t, x,
// y, z and optionally qw, qx, qy, qz). Throws naming the file and the waypoint.
std::vector<TimedPose> ReadTrajectoryWaypoints(const Json& trajectory, const std::string& source);

// A pregrasp plan (grasp/pregrasp.h, "format": "pbdvr pregrasp plan"): the waypoints of its
// "trajectory" with the demonstrated hand orientations ("orientations", one per waypoint) as
// tool orientations. The hand frame has x towards the middle finger and z out of the back of the
// hand; a robot hand's tool z is its approach direction, so world_from_tool = world_from_hand *
// Rx(pi) (z into the palm, x along the fingers). The tool point is the plan's position (the
// tracker receiver on the hand).
bool IsPregraspPlan(const Json& j);
std::vector<TimedPose> ReadPregraspWaypoints(const Json& plan, const std::string& source);

// {"robot", "joint_names", "passed", "failing_step", "t", "q", "steps": [problems only]}.
Json SimulationToJson(const SimulationResult& result, const RobotModel& model);
// CSV t,<joint names...> in rad (m for prismatic joints).
std::string JointsCsv(const SimulationResult& result, const RobotModel& model);
// joints.json of a `pbdvr simulate` folder: {"robot", "joint_names", "t", "q"}.
Json JointsJson(const SimulationResult& result, const RobotModel& model);

}  // namespace pbdvr::robot
