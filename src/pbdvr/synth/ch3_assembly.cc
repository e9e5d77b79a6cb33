// Generators ch3-exp1..3 (thesis 3.1.6): a user demonstrates assembly operations in the virtual
// block world with a CyberGlove and a FASTRAK. The session holds only what the devices record
// (glove and tracker samples through the device models of device_noise.h), the scene objects
// and world_from_transmitter; grasps, releases and object poses are left for `pbdvr grasping`
// / `pbdvr tasks` to recompute. The hand: the kinematic model of pbdvr/hand with the pinch
// family of postures.h, placed so that the thumb and index tips close on opposite faces of the
// object; the wrist follows minimum-jerk moves between key poses (reach above the object,
// descend, close, lift, carry, descend, open, withdraw). The expected task list is stored in
// meta "ground_truth_tasks".

#include "pbdvr/synth/ch3_assembly.h"

#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/random.h"
#include "pbdvr/hand/hand_model.h"
#include "pbdvr/hand/postures.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/device_noise.h"
#include "pbdvr/synth/registry.h"

namespace pbdvr::synth {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kTableZ = 0.70;
constexpr double kBox = 0.05;

Isometry3d At(double x, double y, double z, double yaw = 0.0) {
  Isometry3d p = Isometry3d::Identity();
  p.translation() = Vector3d(x, y, z);
  p.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

scene::SceneObject Table() {
  return scene::MakeObject("table", scene::Role::kTable, scene::Shape::kPlane, {1.0, 0.7, 0.0},
                           At(0, 0, kTableZ), "grey");
}

scene::SceneObject Box(const std::string& colour, double x, double y, double yaw = 0.0) {
  return scene::MakeObject(colour + "_box", scene::Role::kGraspable, scene::Shape::kBox,
                           Vector3d::Constant(kBox), At(x, y, kTableZ + 0.5 * kBox, yaw), colour);
}

scene::SceneObject Peg(double x, double y) {
  return scene::MakeObject("cylinder", scene::Role::kGraspable, scene::Shape::kCylinder,
                           {0.012, 0.012, 0.08}, At(x, y, kTableZ + 0.04), "green");
}

scene::SceneObject Container(double x, double y) {
  scene::SceneObject c =
      scene::MakeObject("container", scene::Role::kContainer, scene::Shape::kContainer,
                        {0.12, 0.12, 0.08}, At(x, y, kTableZ + 0.04), "white");
  c.hole_radius_m = 0.02;
  c.hole_depth_m = 0.06;
  return c;
}

// One operation of a demonstration: move `object` to `place` (its centre pose); `gap_m` leaves
// the object that far above its support when let go (experiment 3's "nearly on top").
struct Step {
  std::string object;
  Isometry3d place;
};

// Key poses of the wrist with the hand closure, interpolated by minimum jerk.
struct Key {
  double t_s;
  Isometry3d receiver;
  double closure;
};

double MinJerk(double s) { return s * s * s * (10 - 15 * s + 6 * s * s); }

Isometry3d Blend(const Isometry3d& a, const Isometry3d& b, double s) {
  Isometry3d out = Isometry3d::Identity();
  out.translation() = (1 - s) * a.translation() + s * b.translation();
  out.linear() =
      Eigen::Quaterniond(a.linear()).slerp(s, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  return out;
}

std::pair<Isometry3d, double> Sample(const std::vector<Key>& keys, double t) {
  if (t <= keys.front().t_s) return {keys.front().receiver, keys.front().closure};
  for (size_t i = 1; i < keys.size(); ++i) {
    if (t <= keys[i].t_s) {
      const double s = MinJerk((t - keys[i - 1].t_s) / (keys[i].t_s - keys[i - 1].t_s));
      return {Blend(keys[i - 1].receiver, keys[i].receiver, s),
              (1 - s) * keys[i - 1].closure + s * keys[i].closure};
    }
  }
  return {keys.back().receiver, keys.back().closure};
}

Isometry3d Raised(const Isometry3d& p, double dz) {
  Isometry3d q = p;
  q.translation().z() += dz;
  return q;
}

// Builds the wrist key poses for the steps (the true motion the devices then measure).
std::vector<Key> Plan(const scene::Scene& scene, const std::vector<Step>& steps, Rng& rng) {
  const hand::HandModel model;
  std::map<std::string, Isometry3d> poses;
  for (const auto& o : scene.objects) poses[o.name] = o.world_from_object;
  std::vector<Key> keys;
  double t = 0.0;
  auto add = [&](double duration, const Isometry3d& r, double c) {
    t += duration;
    keys.push_back({t, r, c});
  };
  auto travel = [&](const Isometry3d& a, const Isometry3d& b) {
    const double d = (a.translation() - b.translation()).norm();
    return std::max(0.6, d / rng.Uniform(0.25, 0.35));  // average speed 0.25-0.35 m/s
  };
  bool first = true;
  for (const auto& step : steps) {
    const scene::SceneObject& o = scene.Require(step.object, "ch3 plan");
    const Isometry3d pick = poses[o.name];
    // Grasp a box at its centre, the cylinder 2.5 cm below its top (clear of the container).
    const double grasp_dz = o.shape == scene::Shape::kCylinder ? 0.5 * o.size_m.z() - 0.025 : 0.0;
    const double width = o.shape == scene::Shape::kCylinder ? 2 * o.size_m.x() : o.size_m.y();
    const Vector3d grip_axis = pick.linear() * Vector3d::UnitY();
    const auto pinch =
        hand::PlacePinch(model, pick * Vector3d(0, 0, grasp_dz), grip_axis, width, 0.001);
    const Isometry3d object_from_receiver = pick.inverse() * pinch.world_from_receiver;
    const Isometry3d place_receiver = step.place * object_from_receiver;
    const double lift = 0.12;
    if (first) {
      keys.push_back(
          {0.0,
           Raised(pinch.world_from_receiver, 0.2) * Isometry3d(Eigen::Translation3d(-0.1, -0.1, 0)),
           0.0});
      add(0.5, keys.back().receiver, 0.0);  // at rest before the first reach
      first = false;
    }
    const Isometry3d above_pick = Raised(pinch.world_from_receiver, lift);
    add(travel(keys.back().receiver, above_pick), above_pick, 0.0);
    add(rng.Uniform(0.7, 0.9), pinch.world_from_receiver, 0.0);
    add(rng.Uniform(0.5, 0.7), pinch.world_from_receiver, pinch.closure);
    add(0.2, pinch.world_from_receiver, pinch.closure);
    add(rng.Uniform(0.7, 0.9), above_pick, pinch.closure);
    const Isometry3d above_place = Raised(place_receiver, lift);
    add(travel(above_pick, above_place), above_place, pinch.closure);
    add(rng.Uniform(0.7, 0.9), place_receiver, pinch.closure);
    add(0.2, place_receiver, pinch.closure);
    add(rng.Uniform(0.5, 0.7), place_receiver, 0.0);
    add(rng.Uniform(0.6, 0.8), Raised(place_receiver, lift), 0.0);
    poses[o.name] = step.place;
  }
  add(0.5, keys.back().receiver, 0.0);
  return keys;
}

// Experiment definitions: the demonstrated steps, jittered by the seed.
std::vector<Step> Steps(int experiment, const scene::Scene& scene, Rng& rng) {
  auto jit = [&](double m) { return rng.Uniform(-m, m); };
  // Each place draws its jitters yaw first, then z (when it has one), y, x: the order GCC gave
  // the unsequenced arguments of At(x + jit(), y + jit(), z, jit()), fixed for every compiler.
  auto jittered_at = [&](double x, double y, double z, double yaw, double m_xy, double m_yaw) {
    const double dyaw = jit(m_yaw);
    const double dy = jit(m_xy);
    const double dx = jit(m_xy);
    return At(x + dx, y + dy, z, yaw + dyaw);
  };
  // The cylinder's place in the container hole: y, then x.
  auto into = [&](const Isometry3d& c, double z) {
    const double dy = jit(0.004);
    const double dx = jit(0.004);
    return At(c.translation().x() + dx, c.translation().y() + dy, z);
  };
  // A box released 1.2-2 cm above the one below it, a few mm off: yaw, z, y, x.
  auto above = [&](const Isometry3d& below) {
    const double dyaw = jit(0.1);
    const double dz = rng.Uniform(0.012, 0.02);
    const double dy = jit(0.006);
    const double dx = jit(0.006);
    return below * At(dx, dy, kBox + dz, dyaw);
  };
  const double zb = kTableZ + 0.5 * kBox;
  std::vector<Step> s;
  if (experiment == 1) {
    // Eight pick-and-place actions on the table: the front row to the back row, then back to
    // the front row in reverse colour order, each with a new yaw.
    const char* colours[] = {"red", "green", "blue", "yellow"};
    const double xs[] = {-0.27, -0.09, 0.09, 0.27};
    for (int i = 0; i < 4; ++i) {
      s.push_back({std::string(colours[i]) + "_box", jittered_at(xs[i], 0.12, zb, 0.0, 0.01, 0.4)});
    }
    for (int i = 0; i < 4; ++i) {
      s.push_back(
          {std::string(colours[i]) + "_box", jittered_at(xs[3 - i], -0.12, zb, 0.0, 0.01, 0.4)});
    }
  } else if (experiment == 2) {
    // The cylinder into the container (bottom 3 cm into the hole), the yellow box to a new place,
    // the blue box on top of the yellow one.
    const Isometry3d c = scene.Require("container", "ch3").world_from_object;
    const double top = c.translation().z() + 0.04;
    s.push_back({"cylinder", into(c, top - 0.03 + 0.04)});
    const Isometry3d yellow = jittered_at(0.22, 0.12, zb, 0.0, 0.01, 0.3);
    s.push_back({"yellow_box", yellow});
    s.push_back({"blue_box", yellow * jittered_at(0.0, 0.0, kBox, 0.0, 0.004, 0.1)});
  } else {
    // Experiment 3: the blue box turned on the table, the yellow and red boxes released nearly
    // on top (1 to 2 cm above, a few mm off: the snap fixture aligns them), the cylinder into
    // the container.
    const Isometry3d blue = jittered_at(0.05, 0.03, zb, 0.5, 0.01, 0.1);
    s.push_back({"blue_box", blue});
    const Isometry3d yellow_true = blue * At(0, 0, kBox);  // where the fixture puts it
    s.push_back({"yellow_box", above(blue)});
    s.push_back({"red_box", above(yellow_true)});
    const Isometry3d c = scene.Require("container", "ch3").world_from_object;
    s.push_back({"cylinder", into(c, c.translation().z() + 0.04 - 0.03 + 0.04)});
  }
  return s;
}

std::string Generate(int experiment, const GeneratorRequest& req) {
  const scene::Scene scene = Ch3Scene(experiment);
  Rng rng = Rng::Derive(req.random_seed, 300 + experiment);
  const std::vector<Step> steps = Steps(experiment, scene, rng);
  // Experiment 3 releases "nearly on top": the true motion must follow the snapped poses.
  const std::vector<Key> keys = Plan(scene, steps, rng);
  const Isometry3d world_from_transmitter = At(0.0, 0.45, kTableZ - 0.05, M_PI);
  FastrakModel tracker_model;
  CyberGloveModel glove_model;
  Rng noise = Rng::Derive(req.random_seed, 400 + experiment);

  session::WriterOptions wo;
  wo.overwrite = req.overwrite;
  auto writer = session::SessionWriter::Create(req.out, wo);
  writer->SetMeta("generator", fmt::format("ch3-exp{}", experiment));
  writer->SetMeta("seed", std::to_string(req.random_seed));
  writer->SetMeta("subject", "synthetic");
  writer->SetMeta("hand", "right");
  writer->SetMeta("scene", scene.name);
  Json truth = Json::array();
  for (const auto& op : Ch3GroundTruth(experiment)) {
    truth.push_back({{"type", op.type}, {"object", op.object}, {"target", op.target}});
  }
  writer->SetMeta("ground_truth_tasks", truth.dump());
  session::DeviceInfo glove{
      0, "glove", "CyberGlove 22", "synth", glove_model.rate_hz, R"({"sensors":22})"};
  session::DeviceInfo tracker{
      0, "tracker", "FASTRAK", "synth", tracker_model.rate_hz, R"({"stations":[1]})"};
  const int64_t glove_id = writer->AddDevice(glove);
  const int64_t tracker_id = writer->AddDevice(tracker);
  const auto calib = DefaultGloveCalibration(glove_id, 22);
  for (const auto& c : calib) writer->AddCalibration(c);
  writer->AddFrame({"transmitter", "world", world_from_transmitter});
  for (const auto& o : scene::ToSessionObjects(scene)) writer->AddObject(o);
  const double duration = keys.back().t_s;
  int64_t n_tracker = 0, n_glove = 0;
  for (int64_t k = 0;; ++k) {
    const double t = k / tracker_model.rate_hz;
    if (t > duration) break;
    const auto [receiver, closure] = Sample(keys, t);
    auto s = MeasureTracker(world_from_transmitter.inverse() * receiver,
                            static_cast<int64_t>(std::llround(t * 1e9)), 1, tracker_model, noise);
    s.device_id = tracker_id;
    writer->AddTrackerSample(s);
    ++n_tracker;
  }
  for (int64_t k = 0;; ++k) {
    const double t = k / glove_model.rate_hz;
    if (t > duration) break;
    const double closure = Sample(keys, t).second;
    writer->AddGloveSample(MeasureGlove(hand::GloveFromJoints(hand::PinchPosture(closure)),
                                        static_cast<int64_t>(std::llround(t * 1e9)), glove_id,
                                        calib, glove_model, noise));
    ++n_glove;
  }
  writer->Close();
  return fmt::format(
      "wrote {}: ch3-exp{} ({} operations, {:.1f} s, {} tracker and {} glove samples)", req.out,
      experiment, steps.size(), duration, n_tracker, n_glove);
}

}  // namespace

scene::Scene Ch3Scene(int experiment, bool simulation) {
  scene::Scene s;
  s.source = fmt::format("ch3-exp{}{}", experiment, simulation ? "-sim" : "");
  s.name = s.source;
  s.objects.push_back(Table());
  if (experiment == 1) {
    const double xs[] = {-0.27, -0.09, 0.09, 0.27};
    const char* colours[] = {"red", "green", "blue", "yellow"};
    for (int i = 0; i < 4; ++i) s.objects.push_back(Box(colours[i], xs[i], -0.12));
  } else if (experiment == 2) {
    s.objects.push_back(Box("yellow", 0.18, -0.12));
    s.objects.push_back(Box("blue", -0.2, -0.12));
    s.objects.push_back(Peg(0.0, -0.15));
    s.objects.push_back(Container(-0.12, 0.15));
  } else if (!simulation) {
    s.objects.push_back(Box("blue", -0.22, -0.12));
    s.objects.push_back(Box("yellow", 0.0, -0.15));
    s.objects.push_back(Box("red", 0.22, -0.12));
    s.objects.push_back(Peg(0.22, 0.15));
    s.objects.push_back(Container(-0.2, 0.16));
  } else {
    // The simulation workspace: the same objects laid out differently (thesis 3.1.6).
    s.objects.push_back(Box("blue", 0.25, 0.15, 0.3));
    s.objects.push_back(Box("yellow", -0.25, -0.1));
    s.objects.push_back(Box("red", -0.05, -0.2, -0.4));
    s.objects.push_back(Peg(0.3, -0.15));
    s.objects.push_back(Container(-0.22, 0.18));
  }
  return s;
}

std::vector<Ch3Operation> Ch3GroundTruth(int experiment) {
  if (experiment == 1) {
    std::vector<Ch3Operation> ops;
    for (int round = 0; round < 2; ++round) {
      for (const char* c : {"red", "green", "blue", "yellow"}) {
        ops.push_back({"PickAndPlaceOnTable", std::string(c) + "_box", ""});
      }
    }
    return ops;
  }
  if (experiment == 2) {
    return {{"PegInHole", "cylinder", "container"},
            {"PickAndPlaceOnTable", "yellow_box", ""},
            {"PickAndPlaceOnObj", "blue_box", "yellow_box"}};
  }
  return {{"PickAndPlaceOnTable", "blue_box", ""},
          {"PickAndPlaceOnObj", "yellow_box", "blue_box"},
          {"PickAndPlaceOnObj", "red_box", "yellow_box"},
          {"PegInHole", "cylinder", "container"}};
}

std::vector<Generator> Ch3AssemblyGenerators() {
  std::vector<Generator> g;
  const char* what[] = {
      "thesis 3.1.6 exp. 1: eight pick-and-place actions with four boxes (glove + tracker only)",
      "thesis 3.1.6 exp. 2: cylinder into the container, yellow box moved, blue box stacked on it",
      ("thesis 3.1.6 exp. 3: stack of three boxes released nearly on top (snap fixture) and a "
       "peg-in-hole")};
  for (int e = 1; e <= 3; ++e) {
    g.push_back({fmt::format("ch3-exp{}", e), "session", what[e - 1],
                 [e](const GeneratorRequest& r) { return Generate(e, r); }});
  }
  return g;
}

}  // namespace pbdvr::synth
