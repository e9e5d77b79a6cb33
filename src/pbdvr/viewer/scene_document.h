#pragma once
// The viewer's scene document (datasets/README.md, "Viewer scene documents"): one JSON that
// says everything the browser draws, built here from the pipeline's own modules so that what
// the page shows is what the pipeline computes (thesis ch. 2, the virtual environment). The
// page computes nothing: hand segment poses (hand model, eq. 2.4), the grasped object's motion
// (virtual grasping), contacts, robot link poses (forward kinematics) and collisions come from
// here. Tracks are decimated for display only (ViewOptions::rate_hz).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/core/json.h"
#include "pbdvr/hand/hand_model.h"
#include "pbdvr/robot/sim/simulate.h"
#include "pbdvr/scene/grasping.h"
#include "pbdvr/task/recognition.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::viewer {

inline constexpr std::string_view kFormat = "pbdvr-view-scene";
inline constexpr int kVersion = 1;

struct ViewOptions {
  double rate_hz = 60.0;  // display rate of tracks (decimation for display only)
  // Arrays with at least this many numbers are written as "f32:" base64 strings.
  int base64_min_values = 256;
  int curve_samples = 200;  // points of each curve sampled in C++ for drawing
  std::string scene_path;   // scene JSON for sessions without objects or for simulations
  std::string robot;        // robot for a simulation folder (default: the one it names)
  hand::HandModelOptions hand;
  scene::GraspOptions grasp;
  task::RecognitionOptions recognition;
  robot::SimulateOptions simulate;  // base pose and collision margin of a simulation folder

  std::string Check() const;
  // `section`.rate_hz (alias `section`.rate), and the hand, grasp, recognition and simulate
  // options under their own sections.
  void Describe(OptionRegistry& registry, std::string_view section);
};

enum class InputKind {
  kSession,     // .db session file
  kLearn,       // `pbdvr learn` output folder (summary.json)
  kCurve,       // curve JSON (`nurbs fit`)
  kTrajectory,  // trajectory JSON (`pbdvr trajectory`, learn's trajectory_<k>.json)
  kSimulation,  // `pbdvr simulate` output folder (joints.json, verdict.json)
  kMobilePlan,  // `pbdvr mobile plan` JSON
  kScene,       // scene JSON (datasets/scenes)
  kDemos,       // demonstrations CSV (demo,t,x,y,z)
};
std::string_view InputKindName(InputKind kind);

// What `path` is, from its content; throws pbdvr::Error (one line) for a missing path, a FIFO
// or device, a folder that is neither a learn nor a simulate output, or an unknown file.
InputKind DetectInputKind(const std::string& path);

// The document for several inputs at once (merged in order: one world, one timeline). Throws
// pbdvr::Error naming the input for bad data.
Json BuildSceneDocument(const ViewOptions& options, const std::vector<std::string>& paths);

// Numeric arrays: a JSON array below options' threshold, else "f32:" + base64 of little-endian
// float32 values ("f64:" and float64 with `float64`: clocks, whose times must match the
// samples exactly). DecodeNumbers reads every form.
Json EncodeNumbers(const std::vector<double>& values, int base64_min_values, bool float64 = false);
std::vector<double> DecodeNumbers(const Json& j);
std::string Base64Encode(std::string_view bytes);
std::string Base64Decode(std::string_view text);  // throws pbdvr::Error on bad input

// Indices of the samples kept for display at `rate_hz` (t_s ascending): exactly one in each
// display slot [t0 + k / rate, t0 + (k + 1) / rate) that has samples, the first sample and the
// last always (the last replaces its slot's earlier pick). rate_hz <= 0 keeps all.
std::vector<size_t> DecimateIndices(const std::vector<double>& t_s, double rate_hz);

// world_from_node of a capsule drawn on a hand phalanx or a robot link: the document's capsule
// is centred on its node with the axis along z, the hand's runs along the segment's x from its
// origin (hand_model.h), so the node sits mid-phalanx rotated by +90 deg about y.
Eigen::Isometry3d PhalanxNodePose(const hand::HandSegment& segment);
// A capsule between two points: centred between them, z along a -> b (the rotation about the
// axis is the shortest one from z, so it is deterministic).
Eigen::Isometry3d SegmentNodePose(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
// [x, y, z, qw, qx, qy, qz]
std::vector<double> PoseVector(const Eigen::Isometry3d& pose);

// The page with a scene inside (export mode): the bundle's index.html with its
// <script src="viewer.js"></script> replaced by the inlined script and the marker comment
// <!--PBDVR_SCENE--> by <script id="pbdvr-scene" type="application/json">, "</" escaped.
// Throws pbdvr::Error when the page lacks the script tag or the marker.
std::string InlinePage(const std::string& index_html, const std::string& viewer_js,
                       const Json& document);

}  // namespace pbdvr::viewer
