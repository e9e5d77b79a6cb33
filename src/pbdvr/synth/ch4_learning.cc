// Generators ch4-exp4 and ch4-exp5 (see ch4_learning.h).

#include "pbdvr/synth/ch4_learning.h"

#include <filesystem>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/synth/device_noise.h"
#include "pbdvr/synth/motion.h"
#include "pbdvr/synth/registry.h"

namespace pbdvr::synth {
namespace {

constexpr double kRouteY[3] = {-0.14, 0.12, 0.38};

std::vector<Eigen::Vector3d> RouteVia(int route) {
  const Ch4Scene scene;
  const double y = kRouteY[route];
  // Routes A and C pass beside the obstacles, B threads between them (a little higher).
  const double lift = route == 1 ? 0.16 : 0.12;
  return {scene.start_m,
          {0.15, 0.5 * (scene.start_m.y() + y), 0.10},
          {0.3, y, lift},
          {0.45, 0.5 * (scene.goal_m.y() + y), 0.10},
          scene.goal_m};
}

session::Demonstration Demo(const std::string& source, int id,
                            const std::vector<Eigen::Vector3d>& via, int samples,
                            const MotionOptions& motion, uint64_t seed) {
  Rng rng = Rng::Derive(seed, static_cast<uint64_t>(id));
  const std::vector<MotionSample> truth = HumanMotionSamples(via, samples, motion, rng);
  const FastrakModel fastrak;
  session::Demonstration d;
  d.source = source;
  d.index = id;
  d.object = "small_box";
  for (const auto& s : truth) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = s.position_m;
    const session::TrackerSample measured =
        MeasureTracker(pose, static_cast<int64_t>(s.t_s * 1e9), 1, fastrak, rng);
    d.t_s.push_back(s.t_s);
    d.position_m.push_back(measured.position_m);
  }
  return d;
}

MotionOptions BaseMotion() {
  MotionOptions m;
  m.mean_speed_m_s = 0.25;
  m.speed_variation = 0.15;
  m.via_jitter_m = 0.012;
  m.tremor_rms_m = 0.0004;
  return m;
}

std::string Write(const GeneratorRequest& request, const std::vector<session::Demonstration>& d,
                  const std::string& name) {
  if (request.out.empty()) throw Error(name + ": an output CSV path is required (-o)");
  if (!request.overwrite && std::filesystem::exists(request.out)) {
    Fail("{}: {} exists (use --overwrite to replace it)", name, request.out);
  }
  session::WriteDemonstrationsCsv(request.out, d);
  size_t samples = 0;
  for (const auto& x : d) samples += x.position_m.size();
  return fmt::format("{}: {} demonstrations ({} samples) written to {}", name, d.size(), samples,
                     request.out);
}

}  // namespace

const std::vector<int>& Ch4Exp4Routes() {
  static const std::vector<int> routes = {0, 1, 2, 2, 1, 0, 2, 0, 2, 0, 1, 0};
  return routes;
}

std::vector<session::Demonstration> Ch4Exp4Demos(uint64_t seed) {
  std::vector<session::Demonstration> demos;
  const MotionOptions motion = BaseMotion();
  for (int id = 1; id <= 12; ++id) {
    demos.push_back(Demo("ch4-exp4", id, RouteVia(Ch4Exp4Routes()[id - 1]), 159, motion, seed));
  }
  return demos;
}

std::vector<session::Demonstration> Ch4Exp5Demos(uint64_t seed) {
  return Ch4Exp5DemosOnRoute(seed, RouteVia(1));
}

MotionOptions Exp5Motion(int id, int min_wiggles) {
  MotionOptions motion = BaseMotion();
  if (id == 5) {
    motion.wiggle_rate_hz = 1.5;
    motion.wiggle_amplitude_m = 0.025;
    motion.wiggle_frequency_hz = 3.0;
    motion.min_wiggles = min_wiggles;
  }
  return motion;
}

std::vector<session::Demonstration> Ch4Exp5DemosOnRoute(uint64_t seed,
                                                        const std::vector<Eigen::Vector3d>& via,
                                                        int min_wiggles) {
  std::vector<session::Demonstration> demos;
  for (int id = 1; id <= 5; ++id)
    demos.push_back(Demo("ch4-exp5", id, via, 200, Exp5Motion(id, min_wiggles), seed));
  return demos;
}

int Ch4Exp5Wiggles(uint64_t seed, const std::vector<Eigen::Vector3d>& via, int min_wiggles) {
  Rng rng = Rng::Derive(seed, 5);  // the stream Demo gives demo 5
  return static_cast<int>(
      MotionPath(via, Exp5Motion(5, min_wiggles), rng).wiggle_starts_s().size());
}

std::vector<Eigen::Vector3d> Ch4RouteShape(int shape) {
  if (shape >= 0 && shape < 3) return RouteVia(shape);
  Rng rng = Rng::Derive(0x726f757465, static_cast<uint64_t>(shape));
  const Eigen::Vector3d start(0.0, rng.Uniform(-0.1, 0.3), 0.03);
  // y before x: the order GCC gave these unsequenced arguments, fixed for every compiler.
  const double goal_y = rng.Uniform(-0.15, 0.35);
  const Eigen::Vector3d goal(rng.Uniform(0.45, 0.7), goal_y, 0.03);
  const Eigen::Vector3d along = goal - start;
  const Eigen::Vector3d side = Eigen::Vector3d(-along.y(), along.x(), 0.0).normalized();
  std::vector<Eigen::Vector3d> via = {start};
  for (double f : {0.25, 0.5, 0.75}) {
    Eigen::Vector3d p = start + f * along + rng.Normal(0.0, 0.08) * side;
    p.z() = rng.Uniform(0.08, 0.18);
    via.push_back(p);
  }
  via.push_back(goal);
  return via;
}

std::vector<Generator> Ch4LearningGenerators() {
  return {
      {"ch4-exp4", "csv",
       "thesis exp. 4: 12 demonstrations (159 samples) on three routes around a box and a "
       "cylinder (demo,t,x,y,z)",
       [](const GeneratorRequest& r) { return Write(r, Ch4Exp4Demos(r.random_seed), "ch4-exp4"); }},
      {"ch4-exp5", "csv",
       "thesis exp. 5: 5 similar demonstrations (200 samples), the fifth with strong wiggles "
       "(demo,t,x,y,z)",
       [](const GeneratorRequest& r) { return Write(r, Ch4Exp5Demos(r.random_seed), "ch4-exp5"); }},
  };
}

}  // namespace pbdvr::synth
