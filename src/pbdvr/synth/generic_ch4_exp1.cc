// `ch4-exp1`: thesis section 4.4, experiment 1 (figures 4.3 to 4.6): one demonstration of
// picking up a small cubic box on the working plane and putting it down on the other side of
// two static obstacles (a box and a cylinder), avoiding them. The tracker is sampled every
// 20 ms (50 Hz, thesis 4.3: the rate was lowered for these experiments), the glove at its
// native 150 records/s.

#include "pbdvr/synth/ch4_nurbs.h"
#include "pbdvr/synth/registry.h"
#include "pbdvr/synth/scene_session.h"

namespace pbdvr::synth {
namespace {

constexpr double kTrackerRateHz = 50.0;  // 20 ms sampling, thesis 4.3
constexpr double kBoxSideM = 0.05;       // the small cubic box

std::string RunCh4Exp1(const GeneratorRequest& request) {
  Rng rng(request.random_seed);
  SceneSetup setup;
  // The transmitter sits below the table edge, turned by 90 degrees about the vertical.
  setup.world_from_transmitter = Eigen::Isometry3d::Identity();
  setup.world_from_transmitter.translate(Eigen::Vector3d(0.10, 0.0, -0.03));
  setup.world_from_transmitter.rotate(
      Eigen::AngleAxisd(0.5 * 3.141592653589793, Eigen::Vector3d::UnitZ()));
  setup.meta["generator"] = "ch4-exp1";
  setup.meta["notes"] = "thesis 4.4 experiment 1: pick-and-place of a small box past two obstacles";

  const Eigen::Vector3d pick(0.34, -0.25, 0.5 * kBoxSideM);
  const Eigen::Vector3d place(0.34, 0.25, 0.5 * kBoxSideM);
  // The workspace (datasets/scenes/ch4-exp1.json) and the small box at the pick position.
  scene::Scene workspace = Ch4NurbsScene(1);
  workspace.objects.insert(workspace.objects.begin() + 1,
                           scene::MakeObject("box", scene::Role::kGraspable, scene::Shape::kBox,
                                             Eigen::Vector3d::Constant(kBoxSideM), pick, "yellow"));
  setup.objects = scene::ToSessionObjects(workspace);

  // The box is lifted, carried through the gap between the obstacles (x 0.265 .. 0.40) and
  // lowered onto the plane on the other side.
  PickAndPlace spec;
  spec.object = "box";
  spec.object_via = {pick, Eigen::Vector3d(0.34, -0.20, 0.12), Eigen::Vector3d(0.335, 0.0, 0.16),
                     Eigen::Vector3d(0.34, 0.20, 0.12), place};
  spec.transport_motion.speed_variation = 0.15;
  spec.transport_motion.via_jitter_m = 0.007;
  spec.transport_motion.wiggle_rate_hz = 0.0;  // experiment 1 is a clean demonstration
  spec.reach_motion = spec.transport_motion;
  spec.reach_motion.via_jitter_m = 0.0;
  std::vector<Demonstration> demos = {MakePickAndPlace(spec, setup, rng)};

  SceneSessionOptions options;
  options.tracker.rate_hz = kTrackerRateHz;
  return WriteSceneSession(request.out, request.overwrite, setup, demos, options,
                           request.random_seed)
      .summary;
}

}  // namespace

std::vector<Generator> Ch4Exp1Generators() {
  return {{"ch4-exp1", "session",
           "thesis 4.4 experiment 1: one pick-and-place of a small box past two obstacles "
           "(tracker 50 Hz, glove 150 Hz)",
           RunCh4Exp1}};
}

}  // namespace pbdvr::synth
