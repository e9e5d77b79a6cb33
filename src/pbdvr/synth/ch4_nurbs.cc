// `ch4-exp2` and `ch4-exp3`: thesis section 4.4, experiments 2 and 3 (figures 4.7-4.11), the
// data of the two NURBS approximation experiments, as demonstrations CSV (demo,t,x,y,z, world
// frame, metres) that `pbdvr nurbs fit` reads.
// - ch4-exp2: four demonstrations of the same pick-and-place past the obstacles of experiment 1,
//   along quite different paths, one of them with strong involuntary wiggles. Each demonstration
//   is one true motion sampled twice: sparse (6-8 samples, thesis average 7) and dense (24-28,
//   thesis average 26), in OUT/sparse.csv and OUT/dense.csv.
// - ch4-exp3: one demonstration whose path goes through the box obstacle (OUT/demo.csv), and the
//   obstacle (OUT/obstacle.json: {"center": [x,y,z], "size": [sx,sy,sz]}, an axis-aligned box).

#include <filesystem>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/synth/ch4_nurbs.h"
#include "pbdvr/synth/motion.h"
#include "pbdvr/synth/registry.h"

namespace pbdvr::synth {

scene::Scene Ch4NurbsScene(int experiment) {
  if (experiment != 1 && experiment != 3) Fail("Ch4NurbsScene: no experiment {}", experiment);
  scene::Scene s;
  s.name = fmt::format("ch4-exp{}", experiment);
  s.objects = {
      scene::MakeObject("table", scene::Role::kTable, scene::Shape::kPlane, {1.0, 0.8, 0.0},
                        Eigen::Vector3d(0.3, 0.0, 0.0), "grey"),
      scene::MakeObject("obstacle_box", scene::Role::kObstacle, scene::Shape::kBox,
                        {0.10, 0.10, 0.18}, Eigen::Vector3d(0.45, 0.0, 0.09), "red"),
  };
  if (experiment == 1) {
    s.objects.push_back(scene::MakeObject("obstacle_cylinder", scene::Role::kObstacle,
                                          scene::Shape::kCylinder, {0.045, 0.045, 0.22},
                                          Eigen::Vector3d(0.22, 0.02, 0.11), "blue"));
  }
  return s;
}

namespace {

// Pick and place on either side of the obstacles (generic_ch4_exp1.cc).
const Eigen::Vector3d kPick(0.34, -0.25, 0.025);
const Eigen::Vector3d kPlace(0.34, 0.25, 0.025);

session::Demonstration ToDemo(const std::vector<MotionSample>& samples, int index) {
  session::Demonstration d;
  d.source = "synth";
  d.index = index;
  for (const auto& s : samples) {
    d.t_s.push_back(s.t_s);
    d.position_m.push_back(s.position_m);
  }
  return d;
}

void RequireFolder(const GeneratorRequest& request) {
  if (request.out.empty()) throw Error("ch4 NURBS generators need -o OUTDIR");
  if (std::filesystem::exists(request.out) && !request.overwrite) {
    Fail("{} exists (use --overwrite to replace it)", request.out);
  }
}

std::string RunCh4Exp2(const GeneratorRequest& request) {
  RequireFolder(request);
  // Four routes through the gap between the obstacles, differing in the middle (thesis: "the
  // user followed quite different paths"); demonstration 3 has strong wiggles.
  const std::vector<std::vector<Eigen::Vector3d>> routes = {
      {kPick, {0.33, -0.18, 0.13}, {0.31, 0.0, 0.17}, {0.33, 0.18, 0.12}, kPlace},
      {kPick, {0.35, -0.18, 0.10}, {0.37, 0.0, 0.13}, {0.35, 0.18, 0.10}, kPlace},
      {kPick, {0.34, -0.17, 0.15}, {0.34, 0.0, 0.20}, {0.34, 0.17, 0.14}, kPlace},
      {kPick, {0.36, -0.19, 0.12}, {0.35, 0.0, 0.15}, {0.32, 0.19, 0.11}, kPlace},
  };
  std::vector<session::Demonstration> sparse, dense;
  Rng counts(Rng::DeriveU64(request.random_seed, 100));
  for (int d = 0; d < 4; ++d) {
    MotionOptions m;
    m.tremor_rms_m = 0.0015;
    if (d == 2) {
      m.wiggle_rate_hz = 2.5;
      m.wiggle_amplitude_m = 0.025;
      m.wiggle_frequency_hz = 3.0;
    }
    const int n_sparse = static_cast<int>(counts.UniformInt(6, 8));
    const int n_dense = static_cast<int>(counts.UniformInt(24, 28));
    // The same stream for both samplings: one true motion, sampled sparsely and densely.
    Rng a = Rng::Derive(request.random_seed, d), b = Rng::Derive(request.random_seed, d);
    sparse.push_back(ToDemo(HumanMotionSamples(routes[d], n_sparse, m, a), d + 1));
    dense.push_back(ToDemo(HumanMotionSamples(routes[d], n_dense, m, b), d + 1));
  }
  AtomicDir dir(request.out);
  session::WriteDemonstrationsCsv(dir.Path("sparse.csv"), sparse);
  session::WriteDemonstrationsCsv(dir.Path("dense.csv"), dense);
  size_t ns = 0, nd = 0;
  for (int d = 0; d < 4; ++d) ns += sparse[d].t_s.size(), nd += dense[d].t_s.size();
  dir.Commit();
  return fmt::format(
      "4 demonstrations (one with wiggles): {} sparse points ({:.1f}/demo), {} "
      "dense ({:.1f}/demo) -> {}/{{sparse,dense}}.csv",
      ns, ns / 4.0, nd, nd / 4.0, request.out);
}

std::string RunCh4Exp3(const GeneratorRequest& request) {
  RequireFolder(request);
  const scene::SceneObject& box = Ch4NurbsScene(3).Require("obstacle_box", "ch4-exp3");
  const Eigen::Vector3d center = box.world_from_object.translation();
  const Eigen::Vector3d size = box.size_m;
  // The object is carried straight through the box obstacle (thesis: "deliberately").
  const std::vector<Eigen::Vector3d> via = {
      kPick, {0.40, -0.15, 0.11}, {0.45, 0.0, 0.12}, {0.40, 0.15, 0.11}, kPlace};
  MotionOptions m;
  m.tremor_rms_m = 0.001;
  Rng rng = Rng::Derive(request.random_seed, 7);
  const session::Demonstration demo = ToDemo(HumanMotionSamples(via, 40, m, rng), 1);
  AtomicDir dir(request.out);
  session::WriteDemonstrationsCsv(dir.Path("demo.csv"), {demo});
  Json obstacle = {{"name", "obstacle_box"},
                   {"center", {center.x(), center.y(), center.z()}},
                   {"size", {size.x(), size.y(), size.z()}}};
  WriteFileAtomic(dir.Path("obstacle.json"), obstacle.dump(2) + "\n");
  int inside = 0;
  for (const auto& p : demo.position_m) {
    inside += ((p - center).cwiseAbs().array() <= 0.5 * size.array()).all();
  }
  dir.Commit();
  return fmt::format("1 demonstration of {} points, {} inside the box obstacle -> {}/demo.csv",
                     demo.position_m.size(), inside, request.out);
}

}  // namespace

std::vector<Generator> Ch4NurbsGenerators() {
  return {{"ch4-exp2", "folder",
           "thesis 4.4 experiment 2: four demonstrations (one with wiggles), sparse.csv (~7 "
           "points/demo) and dense.csv (~26)",
           RunCh4Exp2},
          {"ch4-exp3", "folder",
           "thesis 4.4 experiment 3: one demonstration through the box obstacle (demo.csv, "
           "obstacle.json)",
           RunCh4Exp3}};
}

}  // namespace pbdvr::synth
