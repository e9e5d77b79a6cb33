#pragma once
// Virtual grasping (thesis 2.2.4.3 and 3.1.1). An object is grasped when at least two fingers,
// one of them the thumb, touch it and the contacts give enough friction; it is released when the
// condition stops holding. While grasped the object keeps receiver_from_object (eq. 2.3).
//
// Friction-cone test (documented in datasets/README.md): for the thumb contact (p_t, n_t) and
// another finger's contact (p_f, n_f), with outward object normals n and the grasp line
// d = (p_f - p_t) / |p_f - p_t|, the pair can squeeze the object when the thumb's push d lies in
// the friction cone around its inward normal -n_t and the finger's push -d in the cone around
// -n_f: angle(d, -n_t) <= atan(mu) and angle(-d, -n_f) <= atan(mu) (two-contact force closure
// with Coulomb friction coefficient mu). The grasp holds when at least min_fingers - 1 fingers
// other than the thumb pass the test with the thumb.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/hand/hand_model.h"
#include "pbdvr/scene/contacts.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/session/session.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::scene {

struct GraspOptions {
  double friction_coefficient = 0.5;  // Coulomb mu: friction cone half-angle atan(mu)
  int min_fingers = 2;                // fingers in force closure with the thumb, thumb included
  double grasp_epsilon_m = 0.004;     // contact distance to start a grasp (m)
  double release_epsilon_m = 0.008;  // contact distance to keep it (hysteresis against glove noise)
  // Visual snap fixture of experiment 3: a box released nearly on top of another is aligned on it.
  bool snap_fixture = false;
  double snap_xy_m = 0.025;      // largest horizontal offset of the centres to snap (m)
  double snap_gap_m = 0.03;      // largest gap between the faces to snap (m)
  double snap_yaw_rad = 0.5;     // largest yaw difference to snap (rad)
  double speed_window_s = 0.05;  // hand speed at release is measured over this window (s)
  // Debounce (glove noise makes the condition flicker at its edges; a real grasp lasts far
  // longer than these): a grasp starts once the condition has held for grasp_confirm_s, a
  // release happens once it has failed for release_confirm_s; both are dated at the first
  // frame of that run. 0 gives the undebounced rule.
  double grasp_confirm_s = 0.1;    // (s)
  double release_confirm_s = 0.1;  // (s)
  // Workspace reset of the peg-in-hole application (thesis 6.3.2: one attempt after another):
  // an object released this long ago, and not grasped again, goes back to its initial pose at
  // the next frame. 0: objects stay where they were let go.
  double return_after_release_s = 0.0;  // (s)

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct GraspCheck {
  bool grasped = false;
  std::vector<std::string> parts;  // contacts that hold the object (thumb first)
  std::string reason;              // why not, when not grasped
};

// The grasp condition on the contacts of one object (contacts of other objects are ignored).
GraspCheck EvaluateGrasp(const std::vector<HandContact>& contacts, std::string_view object,
                         const GraspOptions& options, double epsilon_m);

// One time step of the demonstration: the receiver in the world and the glove's joint angles.
struct HandFrame {
  int64_t t_ns = 0;
  Eigen::Isometry3d world_from_receiver = Eigen::Isometry3d::Identity();
  hand::HandJoints joints;
};

struct GraspingResult {
  enum class Status { kOk, kNoGrasps };
  Status status = Status::kOk;
  std::string message;
  std::vector<session::Event> events;      // grasp / release (data_json: parts, hand speed)
  std::vector<session::ObjectPose> poses;  // initial poses, every frame of a grasped object,
                                           // and the pose after each release (snapped)
  std::vector<session::Contact> contacts;  // contacts within the grasp epsilon, every frame
  PoseMap final_poses;
  int grasps = 0;
  int snaps = 0;
  std::string summary;
};
// The status as a name in lower snake case (e.g. "no_grasps"); empty for a value outside the enum.
std::string_view ToString(GraspingResult::Status status);

// Runs the grasp state machine over the frames (time order; throws on unsorted time). One
// object is held at a time; objects do not fall when released (as in the thesis's virtual
// environment), so a release in mid-air leaves the object where it was let go. Grasp and
// release are debounced (GraspOptions::grasp_confirm_s, release_confirm_s); a release still
// being confirmed when the frames end happens.
GraspingResult RunVirtualGrasping(const GraspOptions& options, const Scene& scene,
                                  const hand::HandModel& model,
                                  const std::vector<HandFrame>& frames);

// The same state machine one frame at a time (the live view of `capture --view`): events and
// object poses as they are decided, exactly those RunVirtualGrasping finds over the same frames
// (it runs this). A grasp or release is dated at the first frame of its debounce run, so it
// appears grasp_confirm_s / release_confirm_s after that time.
class IncrementalGrasping {
 public:
  // scene and model must outlive this.
  IncrementalGrasping(const GraspOptions& options, const Scene& scene,
                      const hand::HandModel& model);
  ~IncrementalGrasping();
  IncrementalGrasping(const IncrementalGrasping&) = delete;
  IncrementalGrasping& operator=(const IncrementalGrasping&) = delete;

  // The next frame (time order; throws when time goes backwards); returns its hand pose.
  const hand::HandPose& Add(const HandFrame& frame);
  const PoseMap& poses() const;  // every object now (the held one moves with the hand)
  const std::string& held() const;
  const std::vector<session::Event>& events() const;  // decided so far, in order
  // Object poses decided so far, in time order: those of RunVirtualGrasping's result, except
  // the frames of a release still being confirmed (they may be taken back). Grows only.
  std::vector<session::ObjectPose> SettledPoses(size_t from) const;
  size_t settled_poses() const;
  const std::vector<HandContact>& contacts() const;  // of the last frame
  size_t frames() const;
  // End of the frames (a release being confirmed happens); the whole result.
  GraspingResult Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The snap fixture applied to a released object: the pose aligned on top of the supporting
// box, or the pose unchanged when no box qualifies. `snapped_on` names the support.
Eigen::Isometry3d SnapOnTop(const GraspOptions& options, const Scene& scene, const PoseMap& poses,
                            const std::string& object, const Eigen::Isometry3d& released,
                            std::string* snapped_on);

}  // namespace pbdvr::scene
