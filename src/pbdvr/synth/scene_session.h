#pragma once
// A complete synthetic demonstration session from a scene and a hand motion: the helper every
// session generator uses (documented in datasets/README.md, "Synthetic data models").
//
//   SceneSetup setup;                        // objects + world_from_transmitter
//   setup.objects = scene::ToSessionObjects(my_scene);
//   Rng rng(seed);
//   PickAndPlace pick;                       // or build a Demonstration by hand
//   pick.object = "box"; pick.object_via = {...};
//   std::vector<Demonstration> demos = {MakePickAndPlace(pick, setup, rng)};
//   SceneSessionResult r = WriteSceneSession(out, overwrite, setup, demos, {}, seed);
//
// What is written: the frame world_from_transmitter, the objects, a FASTRAK (station 1, the
// receiver on the glove's wrist) and a CyberGlove device with its calibration, their samples
// through the device models at their own rates (dropped records leave `gaps` rows with
// reason "dropped"), per demonstration trial_start / trial_end events, grasp / release events
// and, while an object is grasped, its pose at every tracker record:
//   world_from_object(t) = world_from_transmitter * transmitter_from_receiver(t) *
//                          receiver_from_object                       (thesis eq. 2.3)
// with transmitter_from_receiver the *measured* tracker pose and receiver_from_object fixed at
// the grasp. After a demonstration, the objects are put back where they started (the thesis
// resets the workspace between demonstrations). Devices record only during demonstrations;
// the pause between two is a `gaps` row with reason "between_trials".

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/core/random.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/device_noise.h"
#include "pbdvr/synth/motion.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::synth {

struct SceneSetup {
  std::vector<session::ObjectInfo> objects;  // initial_pose = where each object starts
  Eigen::Isometry3d world_from_transmitter = Eigen::Isometry3d::Identity();
  std::map<std::string, std::string> meta;  // extra meta rows (subject, notes, generator...)
};

struct GraspInterval {
  std::string object;      // must be one of the setup's objects
  double grasp_s = 0.0;    // demonstration time of the grasp
  double release_s = 0.0;  // and of the release (> grasp_s)
};

// One demonstration, in its own time (0 .. duration_s).
struct Demonstration {
  // The true receiver pose in the world at demonstration time t (0 <= t <= duration_s).
  std::function<Eigen::Isometry3d(double t_s)> world_from_receiver;
  double duration_s = 0.0;
  std::vector<GraspInterval> grasps;  // in time order, not overlapping
  // Hand closure 0 (open) .. 1 (closed on the object) at time t; when empty, the hand closes
  // during the 0.3 s before each grasp and opens during the 0.3 s after each release.
  std::function<double(double t_s)> closure;
  std::vector<session::Event> events;  // extra events (markers...), t_ns in demonstration time
  // Objects put at these poses before the demonstration starts; any other object that is
  // grasped in it is first put back at its initial pose.
  std::map<std::string, Eigen::Isometry3d> object_start;
};

struct SceneSessionOptions {
  FastrakModel tracker;              // rate, noise, latency, drops of the FASTRAK
  CyberGloveModel glove;             // sensors, noise, rate, drops of the CyberGlove
  bool with_glove = true;            // write the glove device and its samples
  double pause_between_demos_s = 2;  // devices off while the workspace is reset (s)

  std::string Check() const;  // empty when valid
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct SceneSessionResult {
  int64_t tracker_samples = 0, glove_samples = 0;
  int64_t dropped_tracker = 0, dropped_glove = 0;
  int64_t object_poses = 0, events = 0;
  int demonstrations = 0;
  double duration_s = 0.0;  // session time span (s)
  std::string summary;      // one line
};

// The joint angles (rad, sensor order of PROTOCOLS.md for `sensors` = 18 or 22) of a simple
// hand posture: 0 = relaxed open hand, 1 = closed around a small box; linear in between.
std::vector<double> HandPosture(double closure, int sensors);

// Writes `demos` one after the other into a new session file at `path` (atomically: nothing is
// left behind when it fails; an existing `path` is an error unless `overwrite`). The same
// arguments and seed give the same bytes (created_utc is fixed for synthetic sessions).
// Throws pbdvr::Error for invalid options, unknown objects, or bad demonstrations.
SceneSessionResult WriteSceneSession(const std::string& path, bool overwrite,
                                     const SceneSetup& setup,
                                     const std::vector<Demonstration>& demos,
                                     const SceneSessionOptions& options, uint64_t seed);

// The same into an open writer (for generators that add their own rows); the first
// demonstration starts at `start_ns`. Returns the counts; summary is left empty.
SceneSessionResult WriteSceneDemonstrations(session::SessionWriter& writer, const SceneSetup& setup,
                                            const std::vector<Demonstration>& demos,
                                            const SceneSessionOptions& options, Rng& rng,
                                            int64_t start_ns = 0);

// A pick-and-place by a human hand: reach from rest to the object, close the hand, carry the
// object along `object_via` (its centre, world frame; the first point is where it rests, the
// last where it is put), open the hand, withdraw. Each movement follows the human motion model.
struct PickAndPlace {
  std::string object;                       // grasped object (in the setup)
  std::vector<Eigen::Vector3d> object_via;  // object centre path, pick to place
  // Where the receiver (glove wrist) sits relative to the object while it is held.
  Eigen::Isometry3d object_from_receiver = Eigen::Isometry3d(Eigen::Translation3d(-0.06, 0, 0.05));
  Eigen::Vector3d reach_from_m = Eigen::Vector3d(-0.15, -0.10, 0.12);  // hand start, from grasp
  Eigen::Vector3d withdraw_to_m = Eigen::Vector3d(-0.05, 0.0, 0.12);   // hand end, from release
  double grasp_hold_s = 0.5;       // hand still while closing on the object
  double release_hold_s = 0.4;     // hand still while opening
  MotionOptions reach_motion;      // reach and withdraw (no wiggles by default)
  MotionOptions transport_motion;  // the carried object's movement
};

// Draws one pick-and-place demonstration (uses `rng`).
Demonstration MakePickAndPlace(const PickAndPlace& spec, const SceneSetup& setup, Rng& rng);

}  // namespace pbdvr::synth
