// The scene-session helper: what a written session holds, checked against the models and the
// thesis' frame chain (eq. 2.3), determinism, and failures that leave nothing behind.

#include "pbdvr/synth/scene_session.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "testing/temp_dir.h"

namespace pbdvr::synth {
namespace {

namespace fs = std::filesystem;
constexpr double kDegToRad = 3.141592653589793 / 180.0;

using pbdvr::testing::ReadText;
using pbdvr::testing::TempDir;

SceneSetup BoxSetup() {
  SceneSetup setup;
  setup.world_from_transmitter = Eigen::Isometry3d::Identity();
  setup.world_from_transmitter.translate(Eigen::Vector3d(0.1, -0.2, -0.05));
  setup.world_from_transmitter.rotate(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()));
  session::ObjectInfo box;
  box.name = "box";
  box.role = "graspable";
  box.shape = "box";
  box.size_json = R"({"x":0.05,"y":0.05,"z":0.05})";
  box.initial_pose = Eigen::Isometry3d(Eigen::Translation3d(0.3, -0.2, 0.025));
  session::ObjectInfo table;
  table.name = "table";
  table.role = "table";
  table.shape = "plane";
  setup.objects = {table, box};
  return setup;
}

PickAndPlace BoxPick() {
  PickAndPlace p;
  p.object = "box";
  p.object_via = {{0.3, -0.2, 0.025}, {0.32, 0.0, 0.15}, {0.3, 0.2, 0.025}};
  return p;
}

TEST(HandPosture, SizesAndEnds) {
  EXPECT_EQ(HandPosture(0.0, 22).size(), 22u);
  EXPECT_EQ(HandPosture(1.0, 18).size(), 18u);
  const auto open = HandPosture(0.0, 22), closed = HandPosture(1.0, 22),
             half = HandPosture(0.5, 22);
  for (int s = 0; s < 22; ++s) EXPECT_NEAR(half[s], 0.5 * (open[s] + closed[s]), 1e-12);
  EXPECT_GT(closed[5], open[5] + 30 * kDegToRad);  // index PIP flexes
  EXPECT_THROW(HandPosture(0.5, 20), Error);
}

TEST(SceneSession, ContentsFollowTheModels) {
  TempDir tmp;
  const SceneSetup setup = BoxSetup();
  Rng rng(3);
  const auto demo = MakePickAndPlace(BoxPick(), setup, rng);
  const std::string path = tmp.Path("a.db");
  const auto r = WriteSceneSession(path, false, setup, {demo}, {}, 3);
  EXPECT_NE(r.summary.find("a.db"), std::string::npos);

  session::SessionReader s(path);
  EXPECT_EQ(s.Meta().at("created_utc"), "1970-01-01T00:00:00Z");
  const auto devices = s.Devices();
  ASSERT_EQ(devices.size(), 2u);
  EXPECT_EQ(devices[0].kind, "tracker");
  EXPECT_EQ(devices[1].kind, "glove");
  EXPECT_EQ(s.Calibrations().size(), 22u);
  const auto w_t = s.Transform("world", "transmitter");
  ASSERT_TRUE(w_t.has_value());
  EXPECT_TRUE(w_t->isApprox(setup.world_from_transmitter, 1e-12));

  // Rates: 120 Hz tracker (stamped 4 ms late), 150 Hz glove.
  const auto tracker = s.TrackerSamples();
  const auto glove = s.GloveSamples();
  EXPECT_EQ(tracker.front().t_ns, 4'000'000);
  EXPECT_EQ(static_cast<int64_t>(tracker.size()),
            static_cast<int64_t>(std::floor(demo.duration_s * 120.0 + 1e-9)) + 1);
  EXPECT_EQ(static_cast<int64_t>(glove.size()),
            static_cast<int64_t>(std::floor(demo.duration_s * 150.0 + 1e-9)) + 1);
  for (size_t i = 1; i < tracker.size(); ++i) {
    ASSERT_NEAR(tracker[i].t_ns - tracker[i - 1].t_ns, 1e9 / 120.0, 1.0);
  }
  for (size_t i = 1; i < glove.size(); ++i) {
    ASSERT_NEAR(glove[i].t_ns - glove[i - 1].t_ns, 1e9 / 150.0, 1.0);
  }
  for (const auto& g : glove) {
    ASSERT_EQ(g.raw.size(), 22u);
    for (uint8_t b : g.raw) ASSERT_GE(b, 1);
  }

  // Events.
  std::vector<std::string> kinds;
  int64_t grasp_ns = 0, release_ns = 0;
  for (const auto& e : s.Events()) {
    kinds.push_back(e.kind);
    if (e.kind == "grasp") grasp_ns = e.t_ns;
    if (e.kind == "release") release_ns = e.t_ns;
  }
  EXPECT_EQ(kinds, (std::vector<std::string>{"trial_start", "grasp", "release", "trial_end"}));

  // Eq. 2.3: the object rides on the measured receiver with a fixed receiver_from_object.
  const auto poses = s.ObjectPoses({}, "box");
  ASSERT_GT(poses.size(), 20u);
  EXPECT_TRUE(poses.front().world_from_object.isApprox(setup.objects[1].initial_pose, 1e-9));
  std::map<int64_t, Eigen::Isometry3d> measured;
  for (const auto& t : tracker) measured[t.t_ns] = *w_t * t.transmitter_from_receiver();
  const Eigen::Isometry3d r_o0 =
      measured.at(poses.front().t_ns).inverse() * poses.front().world_from_object;
  for (const auto& p : poses) {
    ASSERT_GE(p.t_ns, grasp_ns);
    ASSERT_LE(p.t_ns, release_ns);
    ASSERT_TRUE(measured.count(p.t_ns));
    const Eigen::Isometry3d r_o = measured.at(p.t_ns).inverse() * p.world_from_object;
    ASSERT_TRUE(r_o.isApprox(r_o0, 1e-9));
  }
  // ... and ends where it was put, within the tracker's noise.
  EXPECT_LT(
      (poses.back().world_from_object.translation() - Eigen::Vector3d(0.3, 0.2, 0.025)).norm(),
      0.005);

  // The hand is open before the reach ends and closed while carrying.
  const auto open = HandPosture(0.0, 22), closed = HandPosture(1.0, 22);
  const int64_t mid = (grasp_ns + release_ns) / 2;
  for (const auto& g : glove) {
    if (g.t_ns == 0) {
      for (int k : {5, 8, 12}) EXPECT_NEAR(g.angles_rad[k], open[k], 4.5 * kDegToRad);
    }
    if (std::abs(g.t_ns - mid) < 4'000'000) {
      for (int k : {5, 8, 12}) EXPECT_NEAR(g.angles_rad[k], closed[k], 4.5 * kDegToRad);
    }
  }
}

TEST(SceneSession, DroppedRecordsLeaveGaps) {
  TempDir tmp;
  const SceneSetup setup = BoxSetup();
  Rng rng(5);
  const auto demo = MakePickAndPlace(BoxPick(), setup, rng);
  SceneSessionOptions options;
  options.tracker.drop_probability = 0.1;
  options.glove.drop_probability = 0.1;
  const auto r = WriteSceneSession(tmp.Path("d.db"), false, setup, {demo}, options, 5);
  const double tracker_fraction = static_cast<double>(r.dropped_tracker) /
                                  static_cast<double>(r.dropped_tracker + r.tracker_samples);
  const double glove_fraction =
      static_cast<double>(r.dropped_glove) / static_cast<double>(r.dropped_glove + r.glove_samples);
  EXPECT_NEAR(tracker_fraction, 0.1, 0.04);
  EXPECT_NEAR(glove_fraction, 0.1, 0.04);
  session::SessionReader s(tmp.Path("d.db"));
  const auto tracker = s.TrackerSamples();
  EXPECT_EQ(static_cast<int64_t>(tracker.size()), r.tracker_samples);
  // Every jump in the tracker stream is covered by a "dropped" gap from sample to sample.
  std::set<std::pair<int64_t, int64_t>> gaps;
  for (const auto& g : s.Gaps()) {
    EXPECT_EQ(g.reason, "dropped");
    if (g.device_id == tracker.front().device_id) gaps.insert({g.t_start_ns, g.t_end_ns});
  }
  int jumps = 0;
  for (size_t i = 1; i < tracker.size(); ++i) {
    if (tracker[i].t_ns - tracker[i - 1].t_ns > 1.5e9 / 120.0) {
      ++jumps;
      EXPECT_TRUE(gaps.count({tracker[i - 1].t_ns, tracker[i].t_ns}));
    }
  }
  EXPECT_GT(jumps, 5);
}

TEST(SceneSession, SeveralDemonstrationsResetTheWorkspace) {
  TempDir tmp;
  const SceneSetup setup = BoxSetup();
  Rng rng(8);
  std::vector<Demonstration> demos;
  for (int i = 0; i < 3; ++i) demos.push_back(MakePickAndPlace(BoxPick(), setup, rng));
  SceneSessionOptions options;
  options.pause_between_demos_s = 1.0;
  const auto r = WriteSceneSession(tmp.Path("m.db"), false, setup, demos, options, 8);
  EXPECT_EQ(r.demonstrations, 3);
  session::SessionReader s(tmp.Path("m.db"));
  std::vector<int64_t> starts;
  for (const auto& e : s.Events()) {
    if (e.kind == "trial_start") starts.push_back(e.t_ns);
  }
  ASSERT_EQ(starts.size(), 3u);
  EXPECT_EQ(starts[1], std::llround((demos[0].duration_s + 1.0) * 1e9));
  // At the start of demonstrations 2 and 3 the box is back at its initial pose.
  for (int k : {1, 2}) {
    const auto p = s.ObjectPoses({starts[k], starts[k] + 1}, "box");
    ASSERT_EQ(p.size(), 1u);
    EXPECT_TRUE(p[0].world_from_object.isApprox(setup.objects[1].initial_pose, 1e-12));
  }
  int pauses = 0;
  for (const auto& g : s.Gaps()) pauses += g.reason == "between_trials";
  EXPECT_EQ(pauses, 4);  // two pauses, two devices
  // No tracker samples while paused.
  EXPECT_EQ(s.CountTrackerSamples(),
            static_cast<int64_t>(s.TrackerSamples({0, starts[1]}).size() +
                                 s.TrackerSamples({starts[1], starts[2]}).size() +
                                 s.TrackerSamples({starts[2]}).size()));
  EXPECT_TRUE(
      s.TrackerSamples({std::llround(demos[0].duration_s * 1e9) + 10'000'000, starts[1]}).empty());
}

TEST(SceneSession, SameSeedSameBytes) {
  TempDir tmp;
  const SceneSetup setup = BoxSetup();
  auto write = [&](uint64_t seed, const std::string& name) {
    Rng rng(seed);
    const auto demo = MakePickAndPlace(BoxPick(), setup, rng);
    WriteSceneSession(tmp.Path(name), false, setup, {demo}, {}, seed);
    return ReadText(tmp.Path(name));
  };
  const std::string a = write(11, "a.db"), b = write(11, "b.db"), c = write(12, "c.db");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(SceneSession, FailuresLeaveNothingBehind) {
  TempDir tmp;
  const SceneSetup setup = BoxSetup();
  Rng rng(1);
  const auto demo = MakePickAndPlace(BoxPick(), setup, rng);
  // Existing output without overwrite: an error, and the file is untouched.
  const std::string existing = tmp.Path("exists.db");
  std::ofstream(existing) << "keep";
  EXPECT_THROW(WriteSceneSession(existing, false, setup, {demo}, {}, 1), Error);
  EXPECT_EQ(ReadText(existing), "keep");
  WriteSceneSession(existing, true, setup, {demo}, {}, 1);
  EXPECT_NE(ReadText(existing), "keep");

  Demonstration bad = demo;
  bad.grasps[0].object = "nothing";
  EXPECT_THROW(WriteSceneSession(tmp.Path("bad1.db"), false, setup, {bad}, {}, 1), Error);
  bad = demo;
  bad.world_from_receiver = [](double) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation().x() = NAN;
    return p;
  };
  EXPECT_THROW(WriteSceneSession(tmp.Path("bad2.db"), false, setup, {bad}, {}, 1), Error);
  SceneSessionOptions options;
  options.glove.sensors = 20;
  EXPECT_THROW(WriteSceneSession(tmp.Path("bad3.db"), false, setup, {demo}, options, 1), Error);
  EXPECT_THROW(WriteSceneSession(tmp.Path("bad4.db"), false, setup, {}, {}, 1), Error);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(tmp.dir())) left.push_back(e.path().filename());
  EXPECT_EQ(left, std::vector<std::string>{"exists.db"});

  PickAndPlace wrong = BoxPick();
  wrong.object_via.front() = Eigen::Vector3d(0, 0, 0);
  EXPECT_THROW(MakePickAndPlace(wrong, setup, rng), Error);
}

TEST(SceneSession, EighteenSensorGlove) {
  TempDir tmp;
  const SceneSetup setup = BoxSetup();
  Rng rng(2);
  const auto demo = MakePickAndPlace(BoxPick(), setup, rng);
  SceneSessionOptions options;
  options.glove.sensors = 18;
  WriteSceneSession(tmp.Path("g.db"), false, setup, {demo}, options, 2);
  session::SessionReader s(tmp.Path("g.db"));
  EXPECT_EQ(s.Calibrations().size(), 18u);
  EXPECT_EQ(s.Devices()[1].model, "CyberGlove 18");
  EXPECT_EQ(s.GloveSamples({0, 1})[0].raw.size(), 18u);
}

}  // namespace
}  // namespace pbdvr::synth
