// Thesis 3.1.6: each synthetic experiment, recognised from glove and tracker data alone, gives
// the generated task sequence; the shipped scene files are the generators' scenes.

#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "pbdvr/core/json.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/ch3_assembly.h"
#include "pbdvr/synth/registry.h"
#include "pbdvr/task/demonstration.h"
#include "pbdvr/task/program.h"
#include "pbdvr/task/recognition.h"
#include "testing/temp_dir.h"

namespace pbdvr::task {
namespace {

std::string Generate(int e, uint64_t seed) {
  const std::string path = pbdvr::testing::SuiteTempPath(
      "ch3", "ch3_exp" + std::to_string(e) + "_" + std::to_string(seed) + ".db");
  std::filesystem::remove(path);
  synth::GeneratorRequest req;
  req.random_seed = seed;
  req.out = path;
  synth::FindGenerator("ch3-exp" + std::to_string(e)).run(req);
  return path;
}

RecognitionResult Recognise(const std::string& path, bool snap) {
  LoadOptions load;
  load.recompute = true;
  load.grasp.snap_fixture = snap;
  return RecogniseTasks({}, LoadDemonstration(path, load).demo);
}

class Ch3Experiment : public ::testing::TestWithParam<int> {};

TEST_P(Ch3Experiment, RecognisedSequenceEqualsGroundTruth) {
  const int e = GetParam();
  const std::string path = Generate(e, 1);
  // The session carries only device data: grasping is recomputed from it.
  const session::SessionReader reader(path);
  EXPECT_TRUE(reader.Events().empty());
  const Json truth_meta = Json::parse(reader.Meta().at("ground_truth_tasks"));
  const auto truth = synth::Ch3GroundTruth(e);
  ASSERT_EQ(truth_meta.size(), truth.size());
  const auto r = Recognise(path, e == 3);
  ASSERT_EQ(r.tasks.size(), truth.size()) << r.summary;
  for (size_t i = 0; i < truth.size(); ++i) {
    EXPECT_EQ(TaskTypeName(r.tasks[i].type), truth[i].type) << "task " << i + 1;
    EXPECT_EQ(r.tasks[i].object, truth[i].object) << "task " << i + 1;
    EXPECT_EQ(r.tasks[i].target, truth[i].target) << "task " << i + 1;
    EXPECT_EQ(truth_meta[i]["object"], truth[i].object);
  }
  for (const auto& issue : r.issues) ADD_FAILURE() << issue.message;
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Thesis, Ch3Experiment, ::testing::Values(1, 2, 3));

TEST(Ch3Experiment3, WithoutTheSnapFixtureTheStackIsReleasedInMidAir) {
  const std::string path = Generate(3, 2);
  const auto r = Recognise(path, false);
  ASSERT_FALSE(r.issues.empty());
  EXPECT_EQ(r.issues[0].kind, IssueKind::kReleasedInMidAir);
  EXPECT_EQ(r.issues[0].object, "yellow_box");
  std::filesystem::remove(path);
}

TEST(Ch3Experiment3, ProgramRunsInTheSimulationLayout) {
  const std::string path = Generate(3, 3);
  const auto r = Recognise(path, true);
  const scene::Scene sim = synth::Ch3Scene(3, true);
  const Program p = GenerateProgram({}, r.tasks, r.issues, sim);
  ASSERT_EQ(p.steps.size(), 4u);
  EXPECT_TRUE(p.complete());
  // The blue box is picked where it starts in the simulation workspace.
  const Eigen::Vector3d blue = sim.Require("blue_box", "t").world_from_object.translation();
  EXPECT_NEAR(p.steps[0].basic[0].x_m, blue.x(), 1e-12);
  EXPECT_NEAR(p.steps[0].basic[0].y_m, blue.y(), 1e-12);
  // The yellow box goes onto the blue box's top wherever the blue box was put.
  EXPECT_NEAR(p.steps[1].basic[6].z_m, 0.70 + 0.05 + 0.025, 1e-9);
  EXPECT_NEAR(p.steps[2].basic[6].z_m, 0.70 + 0.10 + 0.025, 1e-9);
  // The cylinder goes down the container's hole axis in the simulation layout.
  const Eigen::Vector3d c = sim.Require("container", "t").world_from_object.translation();
  EXPECT_NEAR(p.steps[3].basic[5].x_m, c.x(), 1e-12);
  std::filesystem::remove(path);
}

TEST(Ch3Scenes, ShippedScenesAreTheGeneratorsScenes) {
  const std::string dir = std::string(PBDVR_SOURCE_DIR) + "/datasets/scenes/";
  for (auto [file, e, sim] : {std::tuple{"ch3-exp1.json", 1, false},
                              {"ch3-exp2.json", 2, false},
                              {"ch3-exp3.json", 3, false},
                              {"ch3-exp3-sim.json", 3, true}}) {
    scene::Scene shipped = scene::ReadScene(dir + file);
    // Same objects; poses compared to 1e-12 (a JSON round trip may change the last bit).
    const scene::Scene made = synth::Ch3Scene(e, sim);
    ASSERT_EQ(shipped.objects.size(), made.objects.size()) << file;
    for (size_t i = 0; i < made.objects.size(); ++i) {
      EXPECT_TRUE(shipped.objects[i].world_from_object.matrix().isApprox(
          made.objects[i].world_from_object.matrix(), 1e-12))
          << file << " " << made.objects[i].name;
      shipped.objects[i].world_from_object = made.objects[i].world_from_object;
    }
    EXPECT_EQ(scene::SceneToJson(shipped)["objects"], scene::SceneToJson(made)["objects"]) << file;
  }
}

}  // namespace
}  // namespace pbdvr::task
