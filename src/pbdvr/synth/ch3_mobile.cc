// `ch3-mobile`: thesis section 3.2, figures 3.6-3.8 (mobile manipulation on the floor plan
// datasets/maps/two_rooms.json). Writes a folder with
// - approach_via.csv, release_via.csv (x,y, m, world frame): the via points a user clicks on
//   the top view (figure 3.6), the intended points plus click noise (SD 3 cm; the first approach
//   point is the robot's start, exact). The release clicks cut the corner of the dividing wall,
//   so that the interpolated release path collides and is replanned by OMPL;
// - task.json: the map, the object (blue_cube on table_b1) and the release table (table_a1):
//   what the demonstration teaches, as `pbdvr mobile plan` takes it;
// - demo.session: the virtual-reality demonstration of figure 3.7 (a synthetic session: glove
//   and tracker through the device models): the hand grasps the blue cube on a virtual copy of
//   table_b1 and releases it on a copy of table_a1 set beside it (the demonstration workspace
//   is a desk-sized scene, not the floor plan; the tables' roles are what carries over).

#include <filesystem>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/synth/registry.h"
#include "pbdvr/synth/scene_session.h"

namespace pbdvr::synth {
namespace {

constexpr double kClickNoiseM = 0.03;

// The clicks the user means (two_rooms.json: door at x = 5 m, y 1.5..2.5 m).
const std::vector<Eigen::Vector2d> kApproach = {{1.0, 3.0}, {3.0, 2.6}, {4.4, 2.0},
                                                {5.6, 2.0}, {7.0, 2.2}, {8.2, 2.2}};
const std::vector<Eigen::Vector2d> kRelease = {
    {7.4, 1.9}, {6.0, 2.9}, {3.9, 2.9}, {2.6, 1.8}, {1.8, 1.6}};

void WriteViaCsv(const std::string& path, const std::vector<Eigen::Vector2d>& via) {
  AtomicFile f(path);
  CsvWriter w(f.stream());
  w.Row({"x", "y"});
  for (const auto& p : via) w << p.x() << p.y(), w.End();
  f.Commit();
}

std::vector<Eigen::Vector2d> Clicks(const std::vector<Eigen::Vector2d>& intended, bool keep_first,
                                    Rng& rng) {
  std::vector<Eigen::Vector2d> out;
  for (size_t k = 0; k < intended.size(); ++k) {
    Eigen::Vector2d p = intended[k];
    if (!(keep_first && k == 0)) {
      // y before x: the order GCC gave these unsequenced arguments, fixed for every compiler.
      const double dy = rng.Normal(0, kClickNoiseM);
      p += Eigen::Vector2d(rng.Normal(0, kClickNoiseM), dy);
    }
    // Millimetre clicks, as read off the screen.
    out.emplace_back(std::round(p.x() * 1000) / 1000, std::round(p.y() * 1000) / 1000);
  }
  return out;
}

session::ObjectInfo MobileTable(const std::string& name, const Eigen::Vector3d& centre) {
  session::ObjectInfo t;
  t.name = name;
  t.role = "table";
  t.shape = "box";
  t.size_json = R"({"x":0.6,"y":0.5,"z":0.04,"colour":"brown"})";
  t.initial_pose = Eigen::Isometry3d(Eigen::Translation3d(centre));
  return t;
}

std::string RunCh3Mobile(const GeneratorRequest& request) {
  if (request.out.empty()) throw Error("ch3-mobile needs -o OUTDIR");
  if (std::filesystem::exists(request.out) && !request.overwrite) {
    Fail("{} exists (use --overwrite to replace it)", request.out);
  }
  Rng clicks = Rng::Derive(request.random_seed, 1);
  const auto approach = Clicks(kApproach, true, clicks);
  const auto release = Clicks(kRelease, false, clicks);

  // The demonstration scene: the two tables side by side, 0.02 m tops at z = 0, the cube on the
  // left one; the tracker transmitter under the desk.
  SceneSetup setup;
  setup.world_from_transmitter = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, -0.02));
  setup.meta["generator"] = "ch3-mobile";
  setup.meta["notes"] =
      "synthetic VR demonstration of thesis figure 3.7: grasp blue_cube on table_b1, release it "
      "on table_a1 (pbdvr synth ch3-mobile)";
  session::ObjectInfo cube;
  cube.name = "blue_cube";
  cube.role = "graspable";
  cube.shape = "box";
  cube.size_json = R"({"x":0.05,"y":0.05,"z":0.05,"colour":"blue"})";
  const Eigen::Vector3d pick(0.35, -0.20, 0.025), place(0.35, 0.25, 0.025);
  cube.initial_pose = Eigen::Isometry3d(Eigen::Translation3d(pick));
  setup.objects = {MobileTable("table_b1", {0.35, -0.20, -0.02}),
                   MobileTable("table_a1", {0.35, 0.30, -0.02}), cube};
  PickAndPlace spec;
  spec.object = "blue_cube";
  spec.object_via = {pick, {0.35, -0.15, 0.10}, {0.35, 0.0, 0.16}, {0.35, 0.20, 0.10}, place};
  spec.transport_motion.tremor_rms_m = 0.001;
  Rng demo_rng = Rng::Derive(request.random_seed, 2);
  const Demonstration demo = MakePickAndPlace(spec, setup, demo_rng);

  AtomicDir dir(request.out);
  WriteViaCsv(dir.Path("approach_via.csv"), approach);
  WriteViaCsv(dir.Path("release_via.csv"), release);
  const Json task = {{"map", "two_rooms"},
                     {"object", "blue_cube"},
                     {"object_table", "table_b1"},
                     {"release_table", "table_a1"},
                     {"release_region", "release_zone"},
                     {"seed", request.random_seed},
                     {"click_noise_sd_m", kClickNoiseM},
                     {"synthetic", true}};
  WriteFileAtomic(dir.Path("task.json"), task.dump(2) + "\n");
  const SceneSessionResult s =
      WriteSceneSession(dir.Path("demo.session"), false, setup, {demo}, {}, request.random_seed);
  dir.Commit();
  return fmt::format(
      "{} approach and {} release via points (click noise {} m), task.json (blue_cube: "
      "table_b1 -> table_a1), demo.session ({:.1f} s, {} tracker and {} glove samples) -> {}",
      approach.size(), release.size(), kClickNoiseM, s.duration_s, s.tracker_samples,
      s.glove_samples, request.out);
}

}  // namespace

std::vector<Generator> Ch3MobileGenerators() {
  return {{"ch3-mobile", "folder",
           "thesis 3.2 figures 3.6-3.8: via points clicked on two_rooms.json for the approach and "
           "release, task.json, and the VR demonstration session (blue cube to the other table)",
           RunCh3Mobile}};
}

}  // namespace pbdvr::synth
