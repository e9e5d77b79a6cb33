#pragma once
// Simulation of a robot task program before execution (thesis 3.1.3-3.1.4): the basic tasks of
// program.json (task/program.h, datasets/README.md "Robot task programs") become tool motions
// of an arm with an on-off gripper, followed by inverse kinematics and checked step by step.
//
// Motion model. The robot starts at rest with the gripper open, pointing down, yaw 0, above the
// first task's pick at the TOP height. Move_xy moves the tool horizontally at the current
// height, Move_z vertically, Rot_z turns the tool about the world z axis (shortest way); each
// move follows a trapezoidal speed law (TrapezoidProfile) and is sampled every
// sample_period_s. AttachObj fixes the object to the tool frame where it is (the gripper holds
// it at its centre); DetachObj leaves it at the tool's pose. With yaw_before_release (the
// default) the Move_xy to the place also turns the tool to θ_f, so that the object is released
// with its demonstrated yaw (table 3.1 lists Rot_z(θ_f) after DetachObj; see datasets/README).
//
// Checks, per waypoint: reachability, joint limits and joint speed (SimulateTrajectory); arm
// and gripper capsules against the scene at its current state (objects move when placed); the
// carried object against every other object. Tolerances:
// - contact: the carried object may touch other objects (its support at the pick, the surface
//   it is placed on) down to a penetration of contact_tolerance_m; deeper is a collision.
// - gripper: the gripper parts (capsules after the arm's links) are not checked against the
//   task's object, its target (support or container) and the objects that support it at the
//   pick and at the place (the fingers close around the object at its centre and may brush
//   the surface under it or the rim of the hole); the arm links are, except against the
//   carried object.
// - attach: AttachObj requires the tool within attach_tolerance_m of the object's centre.
// Object yaw symmetry and grasp forces are not checked.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/core/json.h"
#include "pbdvr/robot/arm/model.h"
#include "pbdvr/robot/sim/simulate.h"
#include "pbdvr/task/program.h"

namespace pbdvr::robot {

// Trapezoidal speed law over a distance: accelerate at `accel` to `speed`, cruise, decelerate
// at `accel`; a triangle (peak sqrt(accel * length)) when the distance is too short.
struct TrapezoidProfile {
  double length = 0.0;  // distance (m or rad)
  double speed = 1.0;   // cruise speed (per s)
  double accel = 1.0;   // acceleration limit (per s^2)
  double Duration() const;
  double Position(double t_s) const;  // distance covered at t (clamped to [0, duration])
};

// One task of a program as read from program.json.
struct ProgramTask {
  int index = 0;
  std::string type, object, target;
  Eigen::Isometry3d pick = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d place = Eigen::Isometry3d::Identity();
  std::vector<task::BasicTask> basic;
};

struct TaskProgram {
  std::string source;     // file name, for messages
  std::string workspace;  // scene name (datasets/scenes/<workspace>.json)
  double table_z_m = 0.0, top_z_m = 0.0;
  std::vector<ProgramTask> tasks;
};

// datasets/scenes/<workspace>.json of the source tree, or `workspace` itself when it names an
// existing .json file; empty when neither exists.
std::string WorkspaceScenePath(const std::string& workspace);

// The scene a program runs in: `scene_path` when given; for a program `pbdvr tasks` resolved
// against a session's own objects (workspace "<session> (objects)"), that session's scene;
// otherwise its workspace's scene file. Throws a pbdvr::Error saying to pass a scene when none
// is found.
scene::Scene ProgramScene(const TaskProgram& program, const std::string& scene_path);

// True when `j` says "format": "pbdvr-task-program".
bool IsTaskProgram(const Json& j);
// Throws pbdvr::Error naming the source and the field ("p.json: tasks[1].basic_tasks[4]: ...").
TaskProgram ReadTaskProgram(const Json& j, const std::string& source);

// Where the robot base stands: at simulate.base_* or at ThesisBasePlacement().
enum class BasePlacement { kOptions, kThesis };
inline constexpr EnumName<BasePlacement> kBasePlacementNames[] = {
    {BasePlacement::kOptions, "options"}, {BasePlacement::kThesis, "thesis"}};
inline std::string_view ToString(BasePlacement p) { return NameOf(p, kBasePlacementNames); }

struct ProgramSimOptions {
  double speed_m_s = 0.1;              // cruise speed of Move_xy / Move_z
  double accel_m_s2 = 0.5;             // acceleration limit of Move_xy / Move_z
  double yaw_speed_rad_s = 1.0;        // cruise speed of Rot_z
  double yaw_accel_rad_s2 = 2.0;       // acceleration limit of Rot_z
  double sample_period_s = 0.05;       // time between waypoints within a move
  double attach_tolerance_m = 0.005;   // AttachObj: tool to object centre, at most
  double contact_tolerance_m = 0.002;  // carried object: allowed penetration (contact)
  // A bare arm (tool frame = flange) gets an on-off gripper of this length along the flange z.
  double bare_arm_gripper_length_m = 0.15;
  bool yaw_before_release = true;  // turn to θ_f during the Move_xy to the place
  // options: the robot base at simulate.base_*; thesis: at ThesisBasePlacement(). Which
  // workspaces are the thesis's is the caller's knowledge (the CLI: ch3-*), not the library's.
  BasePlacement placement = BasePlacement::kOptions;
  std::string Check() const;
  void Describe(OptionRegistry& r, std::string_view section);
};

// Robot base for the thesis's assembly scenes (table 1.0 x 0.7 m at z 0.7 centred at the
// origin): on a 0.4 m riser 0.5 m behind the table's centre (+y, 0.15 m beyond its back
// edge), facing -y. Chosen so that the Puma 560 runs the programs of ch3-exp1..3 with the tool
// pointing down and joints clear of their limits (on the floor the wrist meets its limit when
// lifting to TOP; nearer the table the elbow does).
Eigen::Isometry3d ThesisBasePlacement();

struct BasicStepVerdict {
  int task = 0;      // 1-based, as in program.json
  int step = 0;      // 1-based within the task
  std::string text;  // "Move_z(DOWN)"
  double t_start_s = 0.0, t_end_s = 0.0;
  size_t first_waypoint = 0, end_waypoint = 0;  // waypoints [first, end) belong to this step
  double carried_clearance_m = 0.0;  // smallest distance of the carried object (inf: none)
  double arm_clearance_m = 0.0;      // smallest distance of the robot to the scene
  std::string problem;               // empty when the step passes
  bool passed() const { return problem.empty(); }
  std::string Name() const;  // "task 2 step 7 Move_z(DOWN)"
};

struct ProgramSimulationResult {
  bool passed = true;
  std::string failing_step;  // "task 2 step 7 Move_z(DOWN): ..."
  Eigen::Isometry3d world_from_base = Eigen::Isometry3d::Identity();
  RobotModel model;                  // the robot simulated (with the bare-arm gripper)
  std::vector<TimedPose> waypoints;  // tool poses, world frame
  std::vector<std::string> carried;  // object held at each waypoint ("" none)
  SimulationResult motion;           // joints per waypoint and the IK/limit/speed verdicts
  std::vector<BasicStepVerdict> steps;
  std::map<std::string, Eigen::Isometry3d> final_poses;  // objects at the end
  std::string summary;                                   // one line
};

// Simulates `program` in `scene` (its workspace). Throws pbdvr::Error for a program that
// names an object the scene lacks; every other problem is a failed step in the result.
ProgramSimulationResult SimulateProgram(const ProgramSimOptions& options,
                                        const SimulateOptions& simulate, const RobotModel& model,
                                        const TaskProgram& program, const scene::Scene& scene);

// CSV task,step,op,arg,t_start,t_end,waypoints,carried_clearance_m,arm_clearance_m,passed,
// problem; one row per basic task.
std::string StepsCsv(const ProgramSimulationResult& result);
// The verdict: robot, passed, failing_step, summary and one entry per basic task.
Json ProgramVerdictJson(const ProgramSimulationResult& result);

}  // namespace pbdvr::robot
