// `reach`: a generic data set of reaching movements (not a thesis experiment): eight
// demonstrations of the hand carrying a small marker from a random start to a random goal in
// the FASTRAK's working range, with the full human motion model (speed variation, tremor,
// occasional wiggles) and both devices at their native rates with a few dropped records.

#include <cmath>

#include <fmt/format.h>

#include "pbdvr/synth/registry.h"
#include "pbdvr/synth/scene_session.h"

namespace pbdvr::synth {
namespace {

constexpr int kReachDemonstrations = 8;
constexpr double kMinReachM = 0.20;  // start and goal at least this far apart
constexpr double kMarkerRadiusM = 0.01;

Eigen::Vector3d RandomPoint(Rng& rng) {
  // Above a table at z = 0, in front of the transmitter, within its 76 cm range.
  return {rng.Uniform(0.20, 0.60), rng.Uniform(-0.30, 0.30), rng.Uniform(0.05, 0.35)};
}

std::string RunReach(const GeneratorRequest& request) {
  Rng rng(request.random_seed);
  SceneSetup setup;
  setup.world_from_transmitter = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, -0.02));
  setup.meta["generator"] = "reach";
  setup.meta["notes"] = "synthetic reaching movements carrying a marker (pbdvr synth reach)";

  session::ObjectInfo table;
  table.name = "table";
  table.role = "table";
  table.shape = "plane";
  table.size_json = R"({"x":1.2,"y":1.0,"colour":"grey"})";
  session::ObjectInfo marker;
  marker.name = "marker";
  marker.role = "graspable";
  marker.shape = "sphere";
  marker.size_json = fmt::format(R"({{"radius":{},"colour":"green"}})", kMarkerRadiusM);

  MotionOptions motion;
  motion.speed_variation = 0.15;
  motion.via_jitter_m = 0.0;
  motion.wiggle_rate_hz = 0.15;
  motion.wiggle_amplitude_m = 0.015;
  motion.dwell_s = 0.3;
  // The marker sits in the fingers, ahead of and below the wrist receiver.
  const Eigen::Vector3d receiver_from_marker(0.07, 0.0, -0.03);

  std::vector<Demonstration> demos;
  for (int k = 0; k < kReachDemonstrations; ++k) {
    Eigen::Vector3d start = RandomPoint(rng), goal = RandomPoint(rng);
    while ((goal - start).norm() < kMinReachM) goal = RandomPoint(rng);
    // A slightly curved reach: the midpoint pushed sideways and up.
    Eigen::Vector3d side = (goal - start).cross(Eigen::Vector3d::UnitZ());
    if (side.norm() < 1e-6) side = Eigen::Vector3d::UnitX();
    side.normalize();
    // Up before sideways: the order GCC gave these unsequenced operands, fixed for every compiler.
    const double up = std::abs(rng.Normal(0.0, 0.03));
    const Eigen::Vector3d mid =
        0.5 * (start + goal) + rng.Normal(0.0, 0.03) * side + Eigen::Vector3d(0, 0, up);
    auto path =
        std::make_shared<MotionPath>(std::vector<Eigen::Vector3d>{start, mid, goal}, motion, rng);
    const double yaw = rng.Uniform(-0.5, 0.5);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    Demonstration d;
    d.duration_s = path->duration_s();
    d.grasps.push_back({"marker", 0.0, d.duration_s});
    d.world_from_receiver = [path, q, receiver_from_marker](double t) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translate(path->At(t).position_m - q * receiver_from_marker);
      pose.rotate(q);
      return pose;
    };
    d.closure = [](double) { return 0.6; };  // a pinch that holds the marker all along
    d.object_start["marker"] = Eigen::Isometry3d(Eigen::Translation3d(start));
    if (k == 0) marker.initial_pose = d.object_start["marker"];
    demos.push_back(std::move(d));
  }
  setup.objects = {table, marker};

  SceneSessionOptions options;
  options.tracker.drop_probability = 0.005;
  options.glove.drop_probability = 0.005;
  options.pause_between_demos_s = 1.5;
  return WriteSceneSession(request.out, request.overwrite, setup, demos, options,
                           request.random_seed)
      .summary;
}

}  // namespace

std::vector<Generator> ReachGenerators() {
  return {{"reach", "session",
           "8 reaching movements carrying a marker between random start/goal points "
           "(FASTRAK 120 Hz, CyberGlove 150 Hz, tremor, wiggles, dropped records)",
           RunReach}};
}

}  // namespace pbdvr::synth
