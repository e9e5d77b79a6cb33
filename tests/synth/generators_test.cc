// The registered generators `reach` and `ch4-exp1`: what they write, their rates, the
// geometry of the thesis experiment (obstacles avoided), determinism for a seed.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pbdvr/core/error.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/ch4_nurbs.h"
#include "pbdvr/synth/ch6_devices.h"
#include "pbdvr/synth/registry.h"
#include "testing/library_error.h"
#include "testing/temp_dir.h"

namespace pbdvr::synth {
namespace {

namespace fs = std::filesystem;

using pbdvr::testing::ReadText;
using pbdvr::testing::TempDir;

std::string RunGenerator(const std::string& name, uint64_t seed, const std::string& out) {
  GeneratorRequest request;
  request.random_seed = seed;
  request.out = out;
  return FindGenerator(name).run(request);
}

// Median interval between consecutive samples (s).
double MedianDt(const std::vector<int64_t>& t) {
  std::vector<double> dt;
  for (size_t i = 1; i < t.size(); ++i) dt.push_back((t[i] - t[i - 1]) * 1e-9);
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  return dt[dt.size() / 2];
}

TEST(Registry, NamesAreUniqueAndKnown) {
  std::set<std::string> names;
  for (const auto& g : Generators()) {
    EXPECT_TRUE(names.insert(g.name).second) << g.name;
    EXPECT_FALSE(g.description.empty());
    EXPECT_FALSE(g.output_kind.empty());
    EXPECT_TRUE(g.run);
  }
  EXPECT_TRUE(names.count("reach"));
  EXPECT_TRUE(names.count("ch4-exp1"));
  const std::string unknown = pbdvr::testing::LibraryErrorOf([] { FindGenerator("nope"); });
  EXPECT_NE(unknown.find("ch4-exp1"), std::string::npos);
  EXPECT_EQ(CheckGeneratorName("nope"), unknown);
  EXPECT_EQ(CheckGeneratorName("reach"), "");
}

// Former UsageError sites (issue 17): the generators throw pbdvr::Error, and Generator::check
// gives the same text before any work, for the CLI to report as a usage error.
TEST(Generators, RequestProblemsAreLibraryErrors) {
  GeneratorRequest request;
  request.out = (fs::temp_directory_path() / "pbdvr_never_written").string();
  const Generator& pairs = FindGenerator("registration-pairs");
  EXPECT_EQ(pbdvr::testing::LibraryErrorOf([&] { pairs.run(request); }),
            "synth registration-pairs: --from SESSION is needed");
  EXPECT_EQ(CheckRequest(pairs, request), "synth registration-pairs: --from SESSION is needed");
  const Generator& cohort = FindGenerator("cohort");
  request.subjects = 100001;
  EXPECT_EQ(pbdvr::testing::LibraryErrorOf([&] { cohort.run(request); }),
            "cohort.subjects must be in 1..100000");
  EXPECT_EQ(CheckRequest(cohort, request), "cohort.subjects must be in 1..100000");
  request.subjects = 2;
  EXPECT_EQ(CheckRequest(cohort, request), "");
  EXPECT_EQ(CheckRequest(FindGenerator("reach"), request), "");  // no check: nothing to say
  EXPECT_FALSE(fs::exists(request.out));
  request.out.clear();
  EXPECT_EQ(pbdvr::testing::LibraryErrorOf([&] { FindGenerator("ch3-mobile").run(request); }),
            "ch3-mobile needs -o OUTDIR");
}

// Axis-aligned box of an object from its size_json (cylinders by their bounding box).
struct Aabb {
  Eigen::Vector3d lo, hi;
};
Aabb BoxOf(const session::ObjectInfo& o) {
  const auto j = nlohmann::json::parse(o.size_json);
  Eigen::Vector3d half;
  if (o.shape == "cylinder") {
    half = Eigen::Vector3d(j["radius"], j["radius"], 0.5 * j["height"].get<double>());
  } else {
    half = 0.5 * Eigen::Vector3d(j["x"], j["y"], j["z"]);
  }
  const Eigen::Vector3d c = o.initial_pose.translation();
  return {c - half, c + half};
}
bool Overlap(const Aabb& a, const Aabb& b) {
  return (a.lo.array() < b.hi.array()).all() && (b.lo.array() < a.hi.array()).all();
}

TEST(Ch4Exp1, OneDemonstrationPastTheObstacles) {
  TempDir tmp;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const std::string path = tmp.Path("e" + std::to_string(seed) + ".db");
    const std::string summary = RunGenerator("ch4-exp1", seed, path);
    EXPECT_NE(summary.find("1 demonstration"), std::string::npos) << summary;
    session::SessionReader s(path);
    const auto objects = s.Objects();
    ASSERT_EQ(objects.size(), 4u);
    int obstacles = 0;
    session::ObjectInfo box;
    for (const auto& o : objects) {
      obstacles += o.role == "obstacle";
      if (o.role == "graspable") box = o;
    }
    EXPECT_EQ(obstacles, 2);
    EXPECT_EQ(box.shape, "box");

    // Tracker at 50 Hz (thesis 4.3: 20 ms), glove at 150 Hz.
    std::vector<int64_t> tt, gt;
    for (const auto& t : s.TrackerSamples()) tt.push_back(t.t_ns);
    for (const auto& g : s.GloveSamples()) gt.push_back(g.t_ns);
    EXPECT_NEAR(MedianDt(tt), 0.020, 1e-9);
    EXPECT_NEAR(MedianDt(gt), 1.0 / 150.0, 1e-9);
    EXPECT_NEAR(static_cast<double>(gt.size()) / tt.size(), 3.0, 0.05);

    const auto demos = session::ExtractDemonstrations(s);
    ASSERT_EQ(demos.size(), 1u);
    const auto& d = demos[0];
    EXPECT_EQ(d.object, box.name);
    EXPECT_GT(d.position_m.size(), 50u);
    EXPECT_LT((d.position_m.front() - box.initial_pose.translation()).norm(), 1e-9);
    // Put down on the plane on the other side of the obstacles.
    EXPECT_NEAR(d.position_m.back().y(), 0.25, 0.01);
    EXPECT_NEAR(d.position_m.back().z(), 0.025, 0.005);
    EXPECT_LT(d.position_m.front().y(), -0.2);
    // The carried box never touches an obstacle and stays above the table.
    const Eigen::Vector3d half = 0.5 * (BoxOf(box).hi - BoxOf(box).lo);
    for (const auto& p : d.position_m) {
      EXPECT_GT(p.z() - half.z(), -0.004);
      for (const auto& o : objects) {
        if (o.role != "obstacle") continue;
        ASSERT_FALSE(Overlap({p - half, p + half}, BoxOf(o))) << "seed " << seed << " " << o.name;
      }
    }
  }
}

TEST(Reach, EightReachesBetweenRandomPoints) {
  TempDir tmp;
  const std::string path = tmp.Path("r.db");
  RunGenerator("reach", 4, path);
  session::SessionReader s(path);
  std::vector<int64_t> tt;
  for (const auto& t : s.TrackerSamples()) tt.push_back(t.t_ns);
  EXPECT_NEAR(MedianDt(tt), 1.0 / 120.0, 1e-9);
  const auto demos = session::ExtractDemonstrations(s);
  ASSERT_EQ(demos.size(), 8u);
  std::set<double> starts;
  for (const auto& d : demos) {
    EXPECT_GT((d.position_m.back() - d.position_m.front()).norm(), 0.18);
    starts.insert(d.position_m.front().x());
  }
  EXPECT_EQ(starts.size(), 8u);  // every reach starts somewhere else
  int trials = 0;
  for (const auto& e : s.Events()) trials += e.kind == "trial_start";
  EXPECT_EQ(trials, 8);
  // A few dropped records across seeds, each recorded as a gap.
  int dropped = 0;
  for (const auto& g : s.Gaps()) dropped += g.reason == "dropped";
  for (uint64_t seed = 5; seed <= 6; ++seed) {
    RunGenerator("reach", seed, tmp.Path("r" + std::to_string(seed) + ".db"));
    for (const auto& g :
         session::SessionReader(tmp.Path("r" + std::to_string(seed) + ".db")).Gaps()) {
      dropped += g.reason == "dropped";
    }
  }
  EXPECT_GT(dropped, 0);
}

TEST(Generators, DeterministicForTheSeed) {
  TempDir tmp;
  for (const std::string name : {"reach", "ch4-exp1"}) {
    RunGenerator(name, 7, tmp.Path(name + "_a.db"));
    RunGenerator(name, 7, tmp.Path(name + "_b.db"));
    RunGenerator(name, 8, tmp.Path(name + "_c.db"));
    const std::string a = ReadText(tmp.Path(name + "_a.db"));
    EXPECT_EQ(a, ReadText(tmp.Path(name + "_b.db"))) << name;
    EXPECT_NE(a, ReadText(tmp.Path(name + "_c.db"))) << name;
  }
}

TEST(Generators, ExistingOutputIsAnError) {
  TempDir tmp;
  const std::string path = tmp.Path("x.db");
  std::ofstream(path) << "keep";
  EXPECT_THROW(RunGenerator("ch4-exp1", 1, path), Error);
  EXPECT_EQ(ReadText(path), "keep");
  GeneratorRequest request;
  request.random_seed = 1;
  request.out = path;
  request.overwrite = true;
  FindGenerator("ch4-exp1").run(request);
  EXPECT_NO_THROW(session::SessionReader{path});
}

// datasets/scenes/ch6-peg-in-hole.json (what capture --fixtures is given) is the scene of
// ch6-devices: the same objects, sizes and poses to the last bit.
TEST(Ch6Devices, TheShippedSceneIsTheGenerators) {
  const auto shipped = scene::SceneToJson(
      scene::ReadScene(PBDVR_SOURCE_DIR "/datasets/scenes/ch6-peg-in-hole.json"));
  EXPECT_EQ(shipped["objects"], scene::SceneToJson(Ch6PegInHoleScene())["objects"]);
  // I_D 5.81 at alpha 1 with h = 0.90 m.
  const scene::Scene scene = Ch6PegInHoleScene();  // held: Require returns into it
  const auto& box = scene.Require("container", "test");
  const auto& peg = scene.Require("peg", "test");
  EXPECT_NEAR((box.world_from_object.translation() - peg.world_from_object.translation()).norm(),
              0.90, 1e-12);
  EXPECT_NEAR(std::log2(0.90 / (2 * (box.hole_radius_m - peg.size_m.x()))), 5.81, 1e-9);
}

// datasets/scenes/ch4-exp1.json and ch4-exp3.json (where the thesis report simulates the robot)
// are the workspace of the ch4-exp1..3 generators, and the ch4-exp1 session records that
// workspace with the small box added: one scene, in Ch4NurbsScene.
TEST(Ch4Nurbs, TheShippedScenesAreTheGenerators) {
  for (const int e : {1, 3}) {
    const std::string file =
        std::string(PBDVR_SOURCE_DIR "/datasets/scenes/ch4-exp") + std::to_string(e) + ".json";
    EXPECT_EQ(scene::SceneToJson(scene::ReadScene(file))["objects"],
              scene::SceneToJson(Ch4NurbsScene(e))["objects"])
        << file;
  }
  TempDir tmp;
  RunGenerator("ch4-exp1", 1, tmp.Path("a.db"));
  const scene::Scene recorded =
      scene::SceneFromSessionObjects(session::SessionReader(tmp.Path("a.db")).Objects(), "a.db");
  const scene::Scene workspace = Ch4NurbsScene(1);
  for (const auto& o : workspace.objects) {
    const auto& r = recorded.Require(o.name, "ch4-exp1 session");
    EXPECT_EQ(r.world_from_object.matrix(), o.world_from_object.matrix()) << o.name;
    EXPECT_EQ(r.size_m, o.size_m) << o.name;
  }
  EXPECT_EQ(recorded.objects.size(), workspace.objects.size() + 1);  // and the graspable box
  EXPECT_EQ(recorded.Require("table", "test").world_from_object.translation(),
            Eigen::Vector3d(0.3, 0.0, 0.0));
}

}  // namespace
}  // namespace pbdvr::synth
