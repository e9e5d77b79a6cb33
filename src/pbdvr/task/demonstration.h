#pragma once
// A logged session as the task stages need it: its scene, world_from_transmitter, the hand
// frames (tracker samples with the glove record held at each), and its grasp/release events and
// object poses, recomputed by virtual grasping when the session has none (or on request).

#include <optional>
#include <string>
#include <vector>

#include "pbdvr/hand/hand_model.h"
#include "pbdvr/scene/grasping.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/session/session.h"
#include "pbdvr/task/recognition.h"

namespace pbdvr::task {

// The session's scene, or the scene file when `scene_path` is given; throws when it has no table
// or no objects.
scene::Scene SessionScene(const session::SessionReader& reader, const std::string& scene_path);

// world_from_transmitter from the session's frames; throws naming the session when missing.
Eigen::Isometry3d SessionWorldFromTransmitter(const session::SessionReader& reader);

// One frame per tracker sample (the first tracker device, its lowest station), each with the
// latest glove record at or before it (the first record for earlier samples). Throws when the
// session has no tracker or no glove samples, or a glove record cannot be decoded.
std::vector<scene::HandFrame> SessionHandFrames(const session::SessionReader& reader,
                                                const Eigen::Isometry3d& world_from_transmitter,
                                                const hand::HandModelOptions& hand_options);

struct LoadOptions {
  std::string scene_path;  // scene file instead of the session's objects
  bool recompute = false;  // recompute grasping even when the session has grasp events
  // Overrides the session's world_from_transmitter (from `pbdvr calibrate registration`).
  std::optional<Eigen::Isometry3d> world_from_transmitter;
  hand::HandModelOptions hand;
  scene::GraspOptions grasp;
};

struct LoadedDemonstration {
  DemonstrationEvents demo;
  bool recomputed = false;                        // grasping was run
  std::optional<scene::GraspingResult> grasping;  // its result when it was
};

LoadedDemonstration LoadDemonstration(const std::string& session_path, const LoadOptions& options);

}  // namespace pbdvr::task
