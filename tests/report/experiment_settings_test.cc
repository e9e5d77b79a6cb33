// The thesis report reads its experiments' settings from experiments/*.toml and its scenes from
// datasets/scenes/ (report/experiments.h): each resolves as `pbdvr run` gives it to the step's
// command, checked against the files' values written out here, so that an edit of a file shows
// up in the report and a file the report cannot read fails here, not in a report run.

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/report/experiments.h"
#include "pbdvr/synth/ch4_learning.h"
#include "pbdvr/synth/ch4_nurbs.h"

namespace pbdvr::report {
namespace {

TEST(ExperimentSettings, NurbsFitsAreTheStepsOfTheTomlFiles) {
  // ch4-exp1.toml [nurbs]: lsq, degree 3, 12 control points, order distance.
  const nurbs::DemoFitOptions e1 = ExperimentFit("ch4-exp1", "nurbs fit");
  EXPECT_EQ(ToString(e1.method), "lsq");
  EXPECT_EQ(e1.lsq.degree, 3);
  EXPECT_EQ(e1.lsq.num_control_points, 12);
  EXPECT_EQ(ToString(e1.order), "distance");
  // ch4-exp2.toml: [nurbs] tolerance 0.05 for all three fits; the steps' flags set the rest.
  const nurbs::DemoFitOptions sparse = ExperimentFit("ch4-exp2", "-o {out}/lsq_sparse.json");
  const nurbs::DemoFitOptions dense = ExperimentFit("ch4-exp2", "-o {out}/lsq_dense.json");
  const nurbs::DemoFitOptions bound = ExperimentFit("ch4-exp2", "-o {out}/errbound_dense.json");
  EXPECT_EQ(sparse.lsq.num_control_points, 6);
  EXPECT_EQ(dense.lsq.num_control_points, 16);
  EXPECT_EQ(ToString(sparse.method), "lsq");
  EXPECT_EQ(ToString(bound.method), "errbound");
  EXPECT_EQ(bound.tolerance_m, 0.05);
  EXPECT_EQ(ToString(bound.order), "distance");
  // ch4-exp3.toml: 9 control points.
  EXPECT_EQ(ExperimentFit("ch4-exp3", "nurbs fit").lsq.num_control_points, 9);
}

// The options the report uses equal a registry resolved from the file alone plus the flags the
// test reads off the step by hand (the flags the step's command would parse).
TEST(ExperimentSettings, SameAsTheFileThenTheStepFlags) {
  nurbs::DemoFitOptions by_hand;
  OptionRegistry r;
  by_hand.Describe(r, "nurbs");
  r.ApplyTomlFile(RepositoryFile("experiments/ch4-exp2.toml"));
  r.Set("nurbs.control_points", "16", "test");
  nurbs::DemoFitOptions report = ExperimentFit("ch4-exp2", "-o {out}/lsq_dense.json");
  OptionRegistry from_report;
  report.Describe(from_report, "nurbs");
  EXPECT_EQ(from_report.ToToml(), r.ToToml());
}

TEST(ExperimentSettings, LearningIsTheTomlFiles) {
  for (const char* name : {"ch4-exp4", "ch4-exp5"}) {
    const traj::LearnOptions o =
        ExperimentLearn(name, "learn {out}/demos.csv --config {config} -o");
    SCOPED_TRACE(name);
    EXPECT_EQ(o.clustering.random_seed, 1u);
    EXPECT_EQ(ToString(o.clustering.equalize.method), "random");
    EXPECT_EQ(ToString(o.clustering.distance.metric), "mean");
    EXPECT_EQ(o.clustering.cluster.threshold_m, 0.05);
    EXPECT_EQ(o.clustering.cluster.num_clusters, 0);
    EXPECT_EQ(o.features.stft.window_samples, 20);
    EXPECT_EQ(o.features.stft.hop_samples, 10);
    EXPECT_EQ(o.features.stft.fft_length, 30);
    EXPECT_EQ(o.features.vq.codebook_size, 64);
    EXPECT_EQ(o.features.hmm.num_states, 10);
    EXPECT_EQ(o.features.hmm.num_mixtures, 2);
    EXPECT_EQ(ToString(o.select.mode), "thesis");
    EXPECT_EQ(o.select.num_selected, 2);
    EXPECT_TRUE(o.fit_trajectories);
    EXPECT_EQ(ToString(o.fit.method), "lsq");
    EXPECT_EQ(ToString(o.fit.order), "arclength");
    EXPECT_EQ(o.fit.lsq.num_control_points, 12);
  }
  // The whole resolved configuration is the file's, key by key.
  traj::LearnOptions by_hand;
  OptionRegistry r;
  by_hand.Describe(r);
  r.ApplyTomlFile(RepositoryFile("experiments/ch4-exp4.toml"));
  traj::LearnOptions report = ExperimentLearn("ch4-exp4", "learn ");
  OptionRegistry from_report;
  report.Describe(from_report);
  EXPECT_EQ(from_report.ToToml(), r.ToToml());
}

TEST(ExperimentSettings, ScenesAreTheShippedFiles) {
  for (const int e : {1, 3}) {
    const scene::Scene s = RepositoryScene("ch4-exp" + std::to_string(e));
    EXPECT_EQ(scene::SceneToJson(s)["objects"],
              scene::SceneToJson(synth::Ch4NurbsScene(e))["objects"]);
  }
  // Experiment 4: synth::Ch4Scene's box and cylinder on a table the report's robot stands beside.
  const synth::Ch4Scene c;
  const scene::Scene s = RepositoryScene("ch4-exp4");
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].role, scene::Role::kTable);
  const scene::SceneObject& box = s.Require("box", "ch4-exp4");
  EXPECT_EQ(box.shape, scene::Shape::kBox);
  EXPECT_EQ(box.size_m, c.box_size_m);
  EXPECT_EQ(box.world_from_object.translation(), c.box_center_m);
  const scene::SceneObject& cylinder = s.Require("cylinder", "ch4-exp4");
  EXPECT_EQ(cylinder.shape, scene::Shape::kCylinder);
  EXPECT_EQ(cylinder.size_m,
            Eigen::Vector3d(c.cylinder_radius_m, c.cylinder_radius_m, c.cylinder_height_m));
  EXPECT_EQ(cylinder.world_from_object.translation(), c.cylinder_center_m);
}

TEST(ExperimentSettings, MissingOrAmbiguousIsAOneLineError) {
  try {
    ExperimentFit("no-such-experiment", "nurbs fit");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("experiments/no-such-experiment.toml not found"), std::string::npos)
        << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  EXPECT_THROW(RepositoryScene("no-such-scene"), Error);
  // ch4-exp2 has three `nurbs fit` steps: the report must name one.
  EXPECT_THROW(ExperimentFit("ch4-exp2", "nurbs fit"), Error);
  EXPECT_THROW(ExperimentFit("ch4-exp1", "no such step"), Error);
}

// A step that sets a key through its command's short flag is refused: the report would not see
// the value.
TEST(ExperimentSettings, ShortFlagsInAStepAreRefused) {
  OptionRegistry r;
  nurbs::DemoFitOptions o;
  o.Describe(r, "nurbs");
  ApplyStepFlags(r, "nurbs fit a.csv --config x.toml --nurbs.control_points 7 -o c.json", "test");
  EXPECT_EQ(o.lsq.num_control_points, 7);
  EXPECT_THROW(ApplyStepFlags(r, "nurbs fit a.csv --control-points 6 -o c.json", "test"), Error);
  EXPECT_THROW(ApplyStepFlags(r, "nurbs fit a.csv --method errbound -o c.json", "test"), Error);
  EXPECT_EQ(o.lsq.num_control_points, 7);
}

std::string StepError(OptionRegistry& r, const std::string& step) {
  try {
    ApplyStepFlags(r, step, "ch4-exp4.toml step");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// An old or misspelt key of one of the command's sections fails as the command itself would;
// a flag of a section the options do not have is the command's business.
TEST(ExperimentSettings, OldAndMisspeltKeysInAStepAreErrors) {
  OptionRegistry r;
  traj::LearnOptions o;
  o.Describe(r);
  EXPECT_EQ(StepError(r, "learn d.csv --learn.random_seed 3 -o out"), "no error");
  EXPECT_EQ(o.clustering.random_seed, 3u);
  EXPECT_EQ(StepError(r, "learn d.csv --learn.seed 4 -o out"),
            "ch4-exp4.toml step: option 'learn.seed' was renamed 'learn.random_seed'");
  EXPECT_EQ(StepError(r, "learn d.csv --hmm.num_states 4 -o out"),
            "ch4-exp4.toml step: unknown option 'hmm.num_states'");
  EXPECT_EQ(StepError(r, "learn d.csv --progress.every 4 -o out"), "no error");
  EXPECT_EQ(o.clustering.random_seed, 3u);
}

}  // namespace
}  // namespace pbdvr::report
