#pragma once
// Task recognition (thesis 3.1.2): the demonstration is segmented by grasp state, a new
// operation at each release, and its type is decided from the object configuration reached:
// PickAndPlaceOnTable (resting on the table plane), PickAndPlaceOnObj (resting on top of
// another object; z_f from the contact relation, the supporting top face) or PegInHole
// (inside a container's hole). Releases that fit none are reported, not guessed: released in
// mid-air, dropped (let go while the hand was moving), regrasped before placing, not upright.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/scene/contacts.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/session/session.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::task {

enum class TaskType { kPickAndPlaceOnTable, kPickAndPlaceOnObj, kPegInHole };
std::string_view TaskTypeName(TaskType type);  // "PickAndPlaceOnTable", ...

// One recognised high-level task; objects are referred to by label (scene object names).
struct HighLevelTask {
  TaskType type = TaskType::kPickAndPlaceOnTable;
  std::string object;
  std::string target;  // OnObj: the supporting object; PegInHole: the container; else empty
  int64_t grasp_t_ns = 0;
  int64_t release_t_ns = 0;
  Eigen::Isometry3d pick_pose = Eigen::Isometry3d::Identity();   // world_from_object at grasp
  Eigen::Isometry3d place_pose = Eigen::Isometry3d::Identity();  // world_from_object at release
  double z_f_m = 0.0;  // OnObj: height of the supporting top face; OnTable: table; Peg: hole top
  // OnObj and PegInHole: the placed object in the target's frame (for other layouts).
  Eigen::Isometry3d target_from_object = Eigen::Isometry3d::Identity();
};

enum class IssueKind { kReleasedInMidAir, kDropped, kRegrasped, kNotUpright, kStillHeld };
std::string_view IssueKindName(IssueKind kind);  // "released_in_mid_air", ...

// A regrasp is reported but the operation goes on; the other kinds lose the operation.
inline bool IsFailure(IssueKind kind) { return kind != IssueKind::kRegrasped; }

struct Issue {
  IssueKind kind = IssueKind::kReleasedInMidAir;
  std::string object;
  int64_t t_ns = 0;
  std::string message;
};

struct RecognitionOptions {
  double support_tolerance_m = 0.01;  // largest gap between faces that still rests on a support
  double footprint_margin_m = 0.005;  // the centre may overhang a support's top by this (m)
  double min_insertion_m = 0.005;     // a peg deeper than this below the container top is in
  double max_tilt_rad = 0.2;          // an object tilted more than this is not upright
  double drop_speed_m_s = 0.3;        // an unsupported release faster than this is a drop
  double regrasp_window_s = 2.0;      // an unsupported release regrasped within this is a regrasp

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct RecognitionResult {
  enum class Status { kComplete, kIssues };
  Status status = Status::kComplete;
  std::string message;
  std::vector<HighLevelTask> tasks;
  std::vector<Issue> issues;
  std::string summary;
};
// The status as a name in lower snake case (e.g. "issues"); empty for a value outside the enum.
std::string_view ToString(RecognitionResult::Status status);

// The demonstration as recognition needs it: the scene (initial layout), the grasp and release
// events, and object poses over time (at least the pose at every grasp and release).
struct DemonstrationEvents {
  scene::Scene scene;
  std::vector<session::Event> events;      // other kinds are ignored; must be in time order
  std::vector<session::ObjectPose> poses;  // any order
};

// Throws pbdvr::Error for events that name an unknown object, unsorted events, a release of an
// object that is not held or a grasp while another object is held.
RecognitionResult RecogniseTasks(const RecognitionOptions& options,
                                 const DemonstrationEvents& demo);

// How a released object rests (exposed for tests): the type and target it would give, or false.
struct Placement {
  bool supported = false;
  TaskType type = TaskType::kPickAndPlaceOnTable;
  std::string target;
  double z_f_m = 0.0;
  bool upright = true;
};
Placement ClassifyPlacement(const RecognitionOptions& options, const scene::Scene& scene,
                            const scene::PoseMap& poses, const std::string& object,
                            const Eigen::Isometry3d& world_from_object);

}  // namespace pbdvr::task
