#pragma once
// Task generation (thesis 3.1.3, table 3.1): each high-level task becomes ten basic tasks of a
// robot with an on-off gripper (Move_xy, Move_z, Rot_z, AttachObj, DetachObj). The program is
// resolved against a workspace layout by object label, so it runs when the objects start
// elsewhere than in the demonstration (experiment 3). program.json is documented in
// datasets/README.md ("Robot task programs").
//
// Heights: every resolved z_m is the height of the held object's centre (the gripper holds the
// object at its centre); the symbolic constants are heights of the object's bottom face: TABLE
// the table plane, z_f the supporting top face, DOWN the container top less the insertion depth,
// TOP the transport plane (table + top_clearance_m).

#include <array>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "pbdvr/scene/scene.h"
#include "pbdvr/task/recognition.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::task {

enum class BasicOp { kMoveXy, kMoveZ, kRotZ, kAttachObj, kDetachObj };
std::string_view BasicOpName(BasicOp op);  // "Move_xy", ...

struct BasicTask {
  BasicOp op = BasicOp::kMoveXy;
  std::string arg;  // symbolic argument as in table 3.1: "x_i, y_i", "TOP", "z_f", "θ_f", ""
  double x_m = 0.0, y_m = 0.0;  // Move_xy
  double z_m = 0.0;             // Move_z: height of the held object's centre
  double yaw_rad = 0.0;         // Rot_z: end-effector yaw about the world z axis
  std::string Text() const;     // "Move_z(TOP)"
};

// The ten basic tasks of table 3.1 for a task type, symbolic only (the report's table 3.1).
std::vector<BasicTask> SymbolicDecomposition(TaskType type);

struct ProgramOptions {
  double top_clearance_m = 0.25;    // TOP: transport plane of the object's bottom above the table
  double insertion_depth_m = 0.03;  // DOWN: peg bottom below the container top when released

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct Environment {
  double table_z_m = 0.0;                  // TABLE
  double top_z_m = 0.0;                    // TOP
  std::map<std::string, double> down_z_m;  // DOWN of each container
};

struct ProgramStep {
  HighLevelTask task;                                       // as demonstrated
  Eigen::Isometry3d pick = Eigen::Isometry3d::Identity();   // in the workspace
  Eigen::Isometry3d place = Eigen::Isometry3d::Identity();  // in the workspace
  std::vector<BasicTask> basic;
};

struct Program {
  std::string session;  // demonstration it came from
  std::string demonstration_scene;
  std::string workspace;  // layout it is resolved against
  Environment environment;
  std::vector<ProgramStep> steps;
  std::vector<Issue> issues;
  bool complete() const;  // no failed operation
  std::string summary;
};

// Resolves the tasks in `workspace` (objects by label; throws pbdvr::Error when a label is
// missing there or the workspace has no table).
Program GenerateProgram(const ProgramOptions& options, const std::vector<HighLevelTask>& tasks,
                        const std::vector<Issue>& issues, const scene::Scene& workspace);

nlohmann::json ProgramToJson(const Program& program);
std::string ProgramListing(const Program& program);

}  // namespace pbdvr::task
