// Scene document invariants against independent references: the hand module's forward
// kinematics, the grasping module's object poses, the robot's link frames; decimation and the
// base64 arrays.

#include "pbdvr/viewer/scene_document.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/random.h"
#include "pbdvr/nurbs/curve_io.h"
#include "pbdvr/robot/arm/kinematics.h"
#include "pbdvr/robot/sim/program_sim.h"
#include "pbdvr/scene/grasping.h"
#include "pbdvr/session/session.h"
#include "pbdvr/task/demonstration.h"
#include "test_data.h"

namespace pbdvr::viewer {
namespace {

using testing::Ch3Exp1Simulation;
using testing::Ch3Exp2Session;
using testing::Ch3Exp3Session;

TEST(ViewerBase64, KnownVectors) {
  EXPECT_EQ(Base64Encode("Man"), "TWFu");
  EXPECT_EQ(Base64Encode("Ma"), "TWE=");
  EXPECT_EQ(Base64Encode("M"), "TQ==");
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Decode("TWFu"), "Man");
  EXPECT_EQ(Base64Decode("TWE="), "Ma");
  EXPECT_EQ(Base64Decode("TQ=="), "M");
  EXPECT_THROW(Base64Decode("TQ="), Error);
  EXPECT_THROW(Base64Decode("T*=="), Error);
}

TEST(ViewerBase64, FloatArraysRoundTrip) {
  Rng rng(7);
  for (size_t count : {0u, 1u, 2u, 3u, 100u, 1001u}) {
    std::vector<double> v(count);
    for (auto& x : v) x = rng.Normal(0.0, 3.0);
    const Json encoded = EncodeNumbers(v, 1);
    ASSERT_TRUE(count == 0 || encoded.is_string());
    const auto back = DecodeNumbers(encoded);
    ASSERT_EQ(back.size(), v.size());
    for (size_t i = 0; i < v.size(); ++i)
      EXPECT_EQ(back[i], static_cast<double>(static_cast<float>(v[i])));
    // Below the threshold: plain JSON numbers, exact.
    const Json plain = EncodeNumbers(v, static_cast<int>(count) + 1);
    ASSERT_TRUE(plain.is_array());
    EXPECT_EQ(DecodeNumbers(plain), v);
  }
}

TEST(ViewerBase64, Float64AndLittleEndianLayout) {
  // 1.0f is 0x3f800000: little-endian bytes 00 00 80 3f.
  EXPECT_EQ(EncodeNumbers({1.0}, 1).get<std::string>(),
            "f32:" + Base64Encode(std::string("\x00\x00\x80\x3f", 4)));
  const double d = -2.5e-7;
  uint64_t u;
  std::memcpy(&u, &d, 8);
  std::string bytes(8, '\0');
  for (int k = 0; k < 8; ++k) bytes[k] = char((u >> (8 * k)) & 255);
  EXPECT_EQ(DecodeNumbers(Json("f64:" + Base64Encode(bytes))), std::vector<double>{d});
  EXPECT_THROW(DecodeNumbers(Json("x32:AAAA")), Error);
}

TEST(ViewerDecimation, OnePerSlotKeepsEndsAndNeverExceedsTheRate) {
  Rng rng(3);
  std::vector<double> t;
  double x = 0.25;
  for (int i = 0; i < 5000; ++i) t.push_back(x += 1.0 / 120.0 + rng.Uniform(0.0, 0.004));
  for (double rate : {1.0, 25.0, 60.0, 119.0, 1000.0}) {
    const auto kept = DecimateIndices(t, rate);
    ASSERT_GE(kept.size(), 2u);
    EXPECT_EQ(kept.front(), 0u);
    EXPECT_EQ(kept.back(), t.size() - 1);
    // Slots counted here independently: every slot with samples has exactly one kept sample.
    std::map<long, int> samples, shown;
    for (size_t i = 0; i < t.size(); ++i) ++samples[std::lround(std::floor((t[i] - t[0]) * rate))];
    for (size_t k = 0; k < kept.size(); ++k) {
      if (k > 0) {
        EXPECT_GT(kept[k], kept[k - 1]);
      }
      ++shown[std::lround(std::floor((t[kept[k]] - t[0]) * rate))];
    }
    for (const auto& [s, n] : samples) EXPECT_EQ(shown[s], 1) << "rate " << rate << " slot " << s;
    // Never above the rate: at most one per slot over the span.
    EXPECT_LE(static_cast<double>(kept.size()), std::floor((t.back() - t.front()) * rate) + 1.0);
  }
  EXPECT_EQ(DecimateIndices(t, 0.0).size(), t.size());
  EXPECT_EQ(DecimateIndices({1.0}, 60.0), std::vector<size_t>{0});
  EXPECT_EQ(DecimateIndices({1.0, 1.001}, 60.0), (std::vector<size_t>{0, 1}));
  EXPECT_TRUE(DecimateIndices({}, 60.0).empty());
}

const Json* FindById(const Json& list, const std::string& id) {
  for (const auto& n : list) {
    if (n["id"] == id) return &n;
  }
  return nullptr;
}

std::vector<const Json*> InLayer(const Json& doc, const std::string& layer) {
  std::vector<const Json*> out;
  for (const auto& n : doc["nodes"]) {
    if (n["layer"] == layer) out.push_back(&n);
  }
  return out;
}

Eigen::Vector3d PositionAt(const std::vector<double>& poses, size_t k) {
  return {poses[7 * k], poses[7 * k + 1], poses[7 * k + 2]};
}
Eigen::Quaterniond RotationAt(const std::vector<double>& poses, size_t k) {
  return Eigen::Quaterniond(poses[7 * k + 3], poses[7 * k + 4], poses[7 * k + 5], poses[7 * k + 6]);
}

class ViewerSessionDocument : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    path_ = Ch3Exp2Session();
    ASSERT_FALSE(path_.empty()) << "pbdvr synth ch3-exp2 failed";
    doc_ = BuildSceneDocument(ViewOptions{}, {path_});
  }
  static std::string path_;
  static Json doc_;
};
std::string ViewerSessionDocument::path_;
Json ViewerSessionDocument::doc_;

TEST_F(ViewerSessionDocument, TopLevelFormat) {
  EXPECT_EQ(doc_["format"], "pbdvr-view-scene");
  EXPECT_EQ(doc_["version"], 1);
  EXPECT_EQ(doc_["frame"], "world");
  ASSERT_TRUE(doc_.contains("time"));
  EXPECT_LT(doc_["time"]["start_s"].get<double>(), doc_["time"]["end_s"].get<double>());
  // Every node's layer is declared, ids are unique, tracks name an existing clock of the right
  // size.
  std::set<std::string> layers, ids;
  for (const auto& l : doc_["layers"]) layers.insert(l["id"]);
  for (const auto& n : doc_["nodes"]) {
    EXPECT_TRUE(layers.count(n["layer"])) << n["id"];
    EXPECT_TRUE(ids.insert(n["id"]).second) << n["id"];
    EXPECT_EQ(n["pose"].size(), 7u);
    if (!n.contains("track")) continue;
    const auto clock = DecodeNumbers(doc_["clocks"].at(n["track"]["clock"].get<std::string>()));
    EXPECT_EQ(DecodeNumbers(n["track"]["poses"]).size(), 7 * clock.size()) << n["id"];
  }
  EXPECT_FALSE(InLayer(doc_, "objects").empty());
  EXPECT_FALSE(InLayer(doc_, "stations").empty());
}

TEST_F(ViewerSessionDocument, HandSegmentsAreTheHandModelAtTheClockTimes) {
  const session::SessionReader reader(path_);
  const auto frames =
      task::SessionHandFrames(reader, task::SessionWorldFromTransmitter(reader), {});
  const hand::HandModel model;
  const auto hand_nodes = InLayer(doc_, "hand");
  const hand::HandPose first =
      model.Pose(frames.front().joints, frames.front().world_from_receiver);
  ASSERT_EQ(hand_nodes.size(), first.segments.size());
  const auto clock =
      DecodeNumbers(doc_["clocks"].at((*hand_nodes[0])["track"]["clock"].get<std::string>()));
  ASSERT_GT(clock.size(), 100u);
  size_t f = 0, checked = 0;
  for (size_t k = 0; k < clock.size(); k += 37) {
    while (f < frames.size() && std::abs(frames[f].t_ns * 1e-9 - clock[k]) > 1e-9) ++f;
    ASSERT_LT(f, frames.size()) << "clock time " << clock[k] << " is not a frame time";
    const hand::HandPose pose = model.Pose(frames[f].joints, frames[f].world_from_receiver);
    for (const Json* node : hand_nodes) {
      const hand::HandSegment* seg = pose.Find((*node)["info"]["part"].get<std::string>());
      ASSERT_NE(seg, nullptr);
      const auto poses = DecodeNumbers((*node)["track"]["poses"]);
      const Eigen::Vector3d p = PositionAt(poses, k);
      const Eigen::Matrix3d r = RotationAt(poses, k).normalized().toRotationMatrix();
      if (seg->is_capsule()) {
        // Capsule centred mid-phalanx, its axis (node z) along the phalanx (segment x).
        const Eigen::Vector3d mid =
            seg->world_from_segment * Eigen::Vector3d(seg->length_m / 2, 0, 0);
        EXPECT_LT((p - mid).norm(), 2e-5) << seg->name;
        EXPECT_GT(r.col(2).dot(seg->world_from_segment.linear().col(0)), 1.0 - 1e-5) << seg->name;
        EXPECT_DOUBLE_EQ((*node)["shape"]["length_m"].get<double>(), seg->length_m);
      } else {
        EXPECT_LT((p - seg->world_from_segment.translation()).norm(), 2e-5);
        EXPECT_LT((r - seg->world_from_segment.linear()).norm(), 1e-5);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 16u * 10u);
}

TEST_F(ViewerSessionDocument, GraspedObjectFollowsTheGraspingModule) {
  const session::SessionReader reader(path_);
  const auto frames =
      task::SessionHandFrames(reader, task::SessionWorldFromTransmitter(reader), {});
  const scene::Scene sc = task::SessionScene(reader, "");
  const auto result = scene::RunVirtualGrasping({}, sc, hand::HandModel(), frames);
  ASSERT_GT(result.grasps, 0);
  std::map<std::pair<std::string, int64_t>, const session::ObjectPose*> reference;
  for (const auto& p : result.poses) reference[{p.object, p.t_ns}] = &p;
  size_t checked = 0;
  for (const Json* node : InLayer(doc_, "objects")) {
    if (!node->contains("track")) continue;
    const std::string object = (*node)["id"];
    const auto clock =
        DecodeNumbers(doc_["clocks"].at((*node)["track"]["clock"].get<std::string>()));
    const auto poses = DecodeNumbers((*node)["track"]["poses"]);
    for (size_t k = 0; k < clock.size(); ++k) {
      const int64_t t_ns = std::llround(clock[k] * 1e9);
      const auto it = reference.find({object, t_ns});
      if (it == reference.end()) {  // every shown pose is one the grasping produced
        ADD_FAILURE() << object << " at " << clock[k] << " s is no grasping pose";
        continue;
      }
      const Eigen::Isometry3d& w = it->second->world_from_object;
      EXPECT_LT((PositionAt(poses, k) - w.translation()).norm(), 2e-5)
          << object << " t " << clock[k];
      EXPECT_GT(std::abs(RotationAt(poses, k).normalized().dot(Eigen::Quaterniond(w.rotation()))),
                1 - 1e-6);
      ++checked;
    }
  }
  EXPECT_GT(checked, 50u) << "no grasped-object sample compared";
  // The grasps and releases are the grasping module's, on the timeline.
  int grasps = 0;
  for (const auto& e : doc_["events"]) grasps += e["kind"] == "grasp";
  EXPECT_EQ(grasps, result.grasps);
}

TEST_F(ViewerSessionDocument, ContactsHighlightPhalanges) {
  size_t highlights = 0;
  for (const Json* node : InLayer(doc_, "hand")) {
    for (const auto& h : (*node)["highlights"]) {
      EXPECT_LE(h["t0_s"].get<double>(), h["t1_s"].get<double>());
      ++highlights;
    }
  }
  EXPECT_GT(highlights, 0u);
  size_t tasks = 0;
  for (const auto& e : doc_["events"]) tasks += e["kind"] == "task";
  EXPECT_EQ(tasks,
            3u);  // ch3-exp2: cylinder into the container, yellow box moved, blue box stacked
}

// The pose of `id` shown at time t: its last track pose at or before t (its fixed pose
// without a track).
Eigen::Isometry3d ShownPose(const Json& doc, const Json& node, double t) {
  std::vector<double> pose = node["pose"].get<std::vector<double>>();
  if (node.contains("track")) {
    const auto clock = DecodeNumbers(doc["clocks"].at(node["track"]["clock"].get<std::string>()));
    const auto poses = DecodeNumbers(node["track"]["poses"]);
    for (size_t k = 0; k < clock.size() && clock[k] <= t + 1e-9; ++k) {
      pose.assign(poses.begin() + 7 * k, poses.begin() + 7 * k + 7);
    }
  }
  Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
  w.translation() = Eigen::Vector3d(pose[0], pose[1], pose[2]);
  w.linear() = Eigen::Quaterniond(pose[3], pose[4], pose[5], pose[6]).normalized().matrix();
  return w;
}

// Experiment 3's stacking (thesis ch. 3): with the snap fixture, a box released nearly on top
// of another is shown resting on it, centred, and the timeline says so; without it the same
// release stays where the hand let go. Reference: the scene's box sizes.
TEST(ViewerSessionSnap, StackedBoxesAreShownOnTheirSupport) {
  const std::string path = Ch3Exp3Session();
  ASSERT_FALSE(path.empty()) << "pbdvr synth ch3-exp3 failed";
  const scene::Scene sc = task::SessionScene(session::SessionReader(path), "");
  ViewOptions snap;
  snap.grasp.snap_fixture = true;
  const Json with = BuildSceneDocument(snap, {path});
  const Json without = BuildSceneDocument(ViewOptions{}, {path});
  static const std::regex re("release (\\w+) on (\\w+)");
  int snapped = 0;
  for (const auto& e : with["events"]) {
    std::smatch m;
    const std::string label = e["label"];
    if (!std::regex_match(label, m, re)) continue;
    const double t = e["t_s"].get<double>() + 1e-6;
    const std::string box_name = m[1], support_name = m[2];
    const Json* box = FindById(with["nodes"], box_name);
    const Json* support = FindById(with["nodes"], support_name);
    ASSERT_TRUE(box && support) << label;
    const Eigen::Isometry3d b = ShownPose(with, *box, t), s = ShownPose(with, *support, t);
    const double on_top = s.translation().z() + sc.Require(support_name, "test").HalfHeight() +
                          sc.Require(box_name, "test").HalfHeight();
    EXPECT_NEAR(b.translation().z(), on_top, 1e-6) << label;
    EXPECT_LT((b.translation() - s.translation()).head<2>().norm(), 1e-6) << label;
    // Without the fixture the box is left above or beside its support, as the hand let go.
    const Eigen::Isometry3d free = ShownPose(without, *FindById(without["nodes"], box_name), t);
    EXPECT_GT((free.translation() - b.translation()).norm(), 1e-3) << label;
    ++snapped;
  }
  EXPECT_GT(snapped, 0) << "no release snapped in ch3-exp3";
  for (const auto& e : without["events"]) {
    if (e["kind"] != "release") continue;
    EXPECT_EQ(e["label"].get<std::string>().find(" on "), std::string::npos) << e["label"];
  }
}

TEST(ViewerSimulationDocument, RobotLinksAreTheRobotsForwardKinematics) {
  const std::string sim = Ch3Exp1Simulation();
  ASSERT_FALSE(sim.empty()) << "synth/tasks/simulate failed";
  ViewOptions options;
  options.rate_hz = 5.0;
  const Json doc = BuildSceneDocument(options, {sim});
  const Json joints = ReadJsonFile(sim + "/joints.json");
  const Json verdict = ReadJsonFile(sim + "/verdict.json");
  // The program ran the bare Puma with the simulator's on-off gripper: a tool 15 cm out along z.
  auto model = robot::LoadRobotModel("puma560");
  model.flange_from_tool.translation().z() += robot::ProgramSimOptions{}.bare_arm_gripper_length_m;
  const Eigen::Isometry3d base = PoseFromJson(verdict["world_from_base"], "verdict");
  const auto links = InLayer(doc, "robot");
  // The Puma 560 has zero-length DH links (no capsule there); the gripper stub is link 7.
  ASSERT_GE(links.size(), 4u);
  ASSERT_NE(FindById(doc["nodes"], "robot/sim/link 7"), nullptr);
  const auto clock =
      DecodeNumbers(doc["clocks"].at((*links[0])["track"]["clock"].get<std::string>()));
  const auto t = joints["t"].get<std::vector<double>>();
  size_t checked = 0;
  for (size_t k = 0; k < clock.size(); k += 7) {
    const size_t w = std::lower_bound(t.begin(), t.end(), clock[k]) - t.begin();
    ASSERT_LT(w, t.size());
    ASSERT_EQ(t[w], clock[k]) << "a clock time that is no waypoint time";
    const auto row = joints["q"][w].get<std::vector<double>>();
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(row.data(), row.size());
    // Link i runs between consecutive joint origins (DH: the link frames), the last to the tool.
    const auto frames = robot::LinkFrames(model, q);
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < model.dof(); ++i) {
      points.push_back(base * (frames[i] * model.joints[i].parent_from_origin).translation());
    }
    points.push_back(base * frames[model.dof()].translation());
    points.push_back(base * frames[model.dof() + 1].translation());
    for (const Json* node : links) {
      const std::string part = (*node)["info"]["part"];
      if (part.rfind("link ", 0) != 0) continue;
      const int i = std::stoi(part.substr(5));
      const auto poses = DecodeNumbers((*node)["track"]["poses"]);
      const Eigen::Vector3d c = PositionAt(poses, k);
      const Eigen::Vector3d z = RotationAt(poses, k).normalized().toRotationMatrix().col(2);
      const double half = (*node)["shape"]["length_m"].get<double>() / 2;
      EXPECT_LT((c - z * half - points[i - 1]).norm(), 1e-4) << part << " at " << clock[k];
      EXPECT_LT((c + z * half - points[i]).norm(), 1e-4) << part << " at " << clock[k];
      ++checked;
    }
  }
  EXPECT_GT(checked, 20u);
  // Decimated for display at 5 Hz, the waypoints themselves untouched.
  EXPECT_LE(static_cast<double>(clock.size()), std::floor((t.back() - t.front()) * 5.0) + 1.0);
  EXPECT_GT(clock.size(), 100u);
  EXPECT_DOUBLE_EQ(clock.front(), t.front());
  EXPECT_DOUBLE_EQ(clock.back(), t.back());
}

TEST(ViewerSimulationDocument, FailingWaypointsRedAtTheToolCollidingLinksHighlighted) {
  const std::string sim = testing::CollidingSimulation();
  ASSERT_FALSE(sim.empty());
  ViewOptions options;
  options.scene_path = testing::kCh3Exp1Scene;
  const Json doc = BuildSceneDocument(options, {sim});
  const Json verdict = ReadJsonFile(sim + "/verdict.json");
  const Json joints = ReadJsonFile(sim + "/joints.json");
  ASSERT_FALSE(verdict["passed"].get<bool>());
  const auto& failed = verdict["failed_steps"];
  ASSERT_GT(failed.size(), 0u);
  ASSERT_EQ(doc["markers"].size(), failed.size());
  const auto model = robot::LoadRobotModel("puma560");
  robot::SimulateOptions placement;
  placement.base_y_m = 0.5;
  placement.base_z_m = 0.4;
  placement.base_yaw_deg = -90;
  const Eigen::Isometry3d base = placement.WorldFromBase();
  std::map<std::string, size_t> collisions_of;
  for (size_t k = 0; k < failed.size(); ++k) {
    const size_t i = failed[k]["index"];
    const auto row = joints["q"][i].get<std::vector<double>>();
    const Eigen::Vector3d tool =
        base *
        robot::ForwardKinematics(model, Eigen::Map<const Eigen::VectorXd>(row.data(), row.size()))
            .translation();
    const auto p = doc["markers"][k]["position_m"].get<std::vector<double>>();
    EXPECT_LT((Eigen::Vector3d(p[0], p[1], p[2]) - tool).norm(), 1e-9) << i;
    EXPECT_EQ(doc["markers"][k]["color"], "#ff0000");
    const std::string problem = failed[k]["problem"];
    const size_t at = problem.find(" collides with ");
    if (at != std::string::npos) ++collisions_of[problem.substr(0, at)];
  }
  ASSERT_FALSE(collisions_of.empty());
  for (const Json* node : InLayer(doc, "robot")) {
    const std::string part = (*node)["info"]["part"];
    EXPECT_EQ((*node)["highlights"].size(), collisions_of[part]) << part;
    for (const auto& h : (*node)["highlights"]) EXPECT_EQ(h["color"], "#ff0000");
  }
  // The scene of --scene is drawn with the robot.
  EXPECT_EQ(InLayer(doc, "objects").size(), 5u);
}

TEST(ViewerMobileDocument, BaseFollowsThePlanAndTheMapIsDrawn) {
  const std::string path = testing::MobilePlan();
  ASSERT_FALSE(path.empty());
  const Json doc = BuildSceneDocument(ViewOptions{}, {path});
  const Json plan = ReadJsonFile(path);
  const Json* base = FindById(doc["nodes"], "robot/plan/base");
  ASSERT_NE(base, nullptr);
  const double h = plan["base"]["base_from_arm"]["t"][2];
  const auto clock = DecodeNumbers(doc["clocks"].at((*base)["track"]["clock"].get<std::string>()));
  const auto poses = DecodeNumbers((*base)["track"]["poses"]);
  std::map<double, Json> samples;
  for (const auto& ph : plan["phases"]) {
    for (const auto& p : ph["base_poses"]) samples[p["t"].get<double>()] = p;
  }
  size_t checked = 0;
  for (size_t k = 0; k < clock.size(); ++k) {
    const auto it = samples.find(clock[k]);
    if (it == samples.end()) continue;  // an arm posture's time: the base interpolated there
    const Json& p = it->second;
    EXPECT_LT((PositionAt(poses, k) - Eigen::Vector3d(p["x"], p["y"], h / 2)).norm(), 1e-5)
        << clock[k];
    const Eigen::Vector3d x_axis = RotationAt(poses, k).normalized().toRotationMatrix().col(0);
    const double yaw = p["yaw"];
    EXPECT_GT(x_axis.dot(Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0)), 1 - 1e-5) << clock[k];
    ++checked;
  }
  EXPECT_GT(checked, 50u);
  size_t walls = 0;
  for (const auto& l : doc["polylines"]) walls += l["layer"] == "floor";
  EXPECT_GT(walls, 4u);
  EXPECT_GE(InLayer(doc, "robot").size(), 3u);  // the base and the Manus's links
}

TEST(ViewerCurveDocument, SamplesLieOnTheCurveAndControlPointsAreTheFile) {
  const std::string path = testing::Ch4Exp3Curve();
  ASSERT_FALSE(path.empty());
  const nurbs::Curve c = nurbs::ReadCurveJson(path);
  const Json doc = BuildSceneDocument(ViewOptions{}, {path});
  ASSERT_EQ(doc["curves"].size(), 1u);
  const Json& curve = doc["curves"][0];
  EXPECT_EQ(curve["nurbs"], ReadJsonFile(path));
  const auto samples = DecodeNumbers(curve["samples_m"]);
  ASSERT_EQ(samples.size(), 3u * 200u);
  for (int i = 0; i < 200; ++i) {
    const auto p = c.Evaluate(c.u_min() + (c.u_max() - c.u_min()) * i / 199.0);
    EXPECT_LT((Eigen::Vector3d(samples[3 * i], samples[3 * i + 1], samples[3 * i + 2]) - p).norm(),
              1e-5)
        << i;
  }
  std::set<std::string> layers;
  for (const auto& l : doc["layers"]) layers.insert(l["id"]);
  EXPECT_TRUE(layers.count("control_points"));
  EXPECT_FALSE(doc.contains("time"));  // a static scene
}

TEST(ViewerLearnDocument, DemosColouredByClusterSelectedSolid) {
  const std::string learn = testing::Ch4Exp4Learn(), csv = testing::Ch4Exp4Demos();
  ASSERT_FALSE(learn.empty());
  const Json doc = BuildSceneDocument(ViewOptions{}, {learn, csv});
  // The learn folder's own tables, read here independently.
  const CsvTable clusters = ReadCsv(learn + "/clusters.csv");
  const CsvTable selection = ReadCsv(learn + "/selection.csv");
  std::map<std::string, int> cluster_of;
  for (size_t r = 0; r < clusters.num_rows(); ++r) {
    cluster_of[clusters.Text(r, clusters.RequireColumn("demo"))] =
        static_cast<int>(clusters.Integer(r, clusters.RequireColumn("cluster")));
  }
  std::map<std::string, bool> selected;
  for (size_t r = 0; r < selection.num_rows(); ++r) {
    selected[selection.Text(r, selection.RequireColumn("demo"))] =
        selection.Integer(r, selection.RequireColumn("selected")) != 0;
  }
  std::map<int, std::string> curve_colour;
  const Json summary = ReadJsonFile(learn + "/summary.json");
  size_t fitted = 0;
  for (const auto& c : summary["clusters"]) fitted += c.contains("trajectory");
  ASSERT_EQ(doc["curves"].size(), fitted);
  for (const auto& c : doc["curves"]) {
    const int k = c["info"]["cluster"];
    curve_colour[k] = c["color"];
    const Json t = ReadJsonFile(learn + "/trajectory_" + std::to_string(k) + ".json");
    EXPECT_EQ(c["nurbs"]["control_points"], t["curve"]["control_points"]);
  }
  size_t demos = 0, dashed = 0;
  for (const auto& p : doc["polylines"]) {
    if (p["layer"] != "demos") continue;
    ++demos;
    const std::string name = std::to_string(p["info"]["demo"].get<int>());
    ASSERT_TRUE(cluster_of.count(name)) << name;
    EXPECT_EQ(p["info"]["cluster"], cluster_of[name]);
    EXPECT_EQ(p["dashed"], !selected[name]) << name;
    dashed += p["dashed"].get<bool>();
    if (curve_colour.count(cluster_of[name])) {
      EXPECT_EQ(p["color"], curve_colour[cluster_of[name]]);
    }
  }
  EXPECT_EQ(demos, clusters.num_rows());
  EXPECT_GT(dashed, 0u);
  EXPECT_LT(dashed, demos);
  ASSERT_EQ(doc["learn"].size(), 1u);
  EXPECT_EQ(doc["learn"][0]["linkage"].size(), ReadCsv(learn + "/linkage.csv").num_rows());
}

// `pbdvr view LEARN_FOLDER` alone: the demonstrations come from the inputs the folder names
// (inputs.txt, relative to it), the same as when their CSV is given beside the folder.
TEST(ViewerLearnDocument, FolderAloneDrawsTheInputsItNames) {
  const std::string learn = testing::Ch4Exp4Learn(), csv = testing::Ch4Exp4Demos();
  ASSERT_FALSE(learn.empty());
  EXPECT_EQ(ReadFile(learn + "/inputs.txt"),
            "# the inputs of `pbdvr learn`, relative to this folder\n../d.csv\n");
  auto demos = [](const Json& doc) {
    std::map<std::string, Json> out;
    for (const auto& p : doc["polylines"]) {
      if (p["layer"] != "demos") continue;
      Json kept = p;
      kept["info"].erase("source");  // the path as given differs
      out[p["id"]] = kept;
    }
    return out;
  };
  const auto alone = demos(BuildSceneDocument(ViewOptions{}, {learn}));
  const auto with_csv = demos(BuildSceneDocument(ViewOptions{}, {learn, csv}));
  EXPECT_EQ(alone.size(), ReadCsv(learn + "/clusters.csv").num_rows());
  EXPECT_EQ(alone, with_csv);

  // The folder moved away from its inputs: drawn without demonstrations, and the summary says
  // which input is missing.
  const std::string moved = testing::DataDir() + "/moved/learn";
  std::filesystem::create_directories(moved);
  std::filesystem::copy(
      learn, moved,
      std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing);
  const Json doc = BuildSceneDocument(ViewOptions{}, {moved});
  EXPECT_TRUE(demos(doc).empty());
  EXPECT_FALSE(doc["curves"].empty());
  EXPECT_NE(doc.dump().find("moved/d.csv, which is missing"), std::string::npos) << doc["summary"];
}

TEST(ViewerMergedDocument, SessionAndCurveInOneWorld) {
  const std::string s = Ch3Exp2Session(), c = testing::Ch4Exp3Curve();
  ASSERT_FALSE(s.empty());
  ASSERT_FALSE(c.empty());
  const Json doc = BuildSceneDocument(ViewOptions{}, {s, c});
  EXPECT_EQ(InLayer(doc, "hand").size(), 16u);
  EXPECT_EQ(doc["curves"].size(), 1u);
  EXPECT_EQ(doc["sources"].size(), 2u);
  // The same session twice: every id still unique.
  const Json twice = BuildSceneDocument(ViewOptions{}, {s, s});
  std::set<std::string> ids;
  for (const auto& n : twice["nodes"]) EXPECT_TRUE(ids.insert(n["id"]).second) << n["id"];
  EXPECT_EQ(InLayer(twice, "hand").size(), 32u);
}

TEST(ViewerInlinePage, ReplacesScriptAndMarkerAndEscapesScriptEnds) {
  const std::string index =
      "<html><head><script "
      "src=\"viewer.js\"></script></head><body><!--PBDVR_SCENE--></body></html>";
  Json doc = {{"title", "a </script><script>alert(1)</script> b"}, {"n", 1}};
  const std::string page = InlinePage(index, "var s = '</script>';", doc);
  EXPECT_EQ(page.find("src=\"viewer.js\""), std::string::npos);
  EXPECT_EQ(page.find("<!--PBDVR_SCENE-->"), std::string::npos);
  // Exactly the two script elements we put: the bundle's and the scene's.
  size_t ends = 0;
  for (size_t at = page.find("</script>"); at != std::string::npos;
       at = page.find("</script>", at + 1))
    ++ends;
  EXPECT_EQ(ends, 2u);
  const std::string open = "<script id=\"pbdvr-scene\" type=\"application/json\">";
  const size_t a = page.find(open);
  ASSERT_NE(a, std::string::npos);
  const size_t b = page.find("</script>", a);
  EXPECT_EQ(Json::parse(page.substr(a + open.size(), b - a - open.size())), doc);
  EXPECT_THROW(InlinePage("<html></html>", "", doc), Error);
}

TEST(ViewerDetectInputKind, RefusesWhatItCannotShow) {
  const std::string dir = testing::DataDir();
  EXPECT_THROW(DetectInputKind(dir + "/missing.db"), Error);
  EXPECT_THROW(DetectInputKind(dir), Error);  // a folder that is no learn/simulate output
  EXPECT_THROW(DetectInputKind("/dev/null"), Error);
  std::ofstream(dir + "/x.json") << "{\"hello\": 1}";
  EXPECT_THROW(DetectInputKind(dir + "/x.json"), Error);
  std::ofstream(dir + "/c.json")
      << "{\"degree\": 1, \"knots\": [0,0,1,1], \"control_points\": [[0,0,0],[1,0,0]]}";
  EXPECT_EQ(DetectInputKind(dir + "/c.json"), InputKind::kCurve);
  const std::string s = Ch3Exp2Session();
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(DetectInputKind(s), InputKind::kSession);
}

}  // namespace
}  // namespace pbdvr::viewer
