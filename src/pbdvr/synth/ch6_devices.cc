// Generator ch6-devices (thesis 6.3): one subject's first peg-in-hole task of experiment 1 as
// the glove and tracker record it, with the events the demonstration environment computes from
// those samples, exactly as `pbdvr capture --fixtures` computes them online: virtual grasping
// (`pbdvr grasping`, the peg back at its start 1 s after each release) and the fixture monitor
// (guidance/fixture_monitor.h: trial_start, fixture_on/off). The attempts follow the subject
// performance model (guidance::SimulateExperiment): each one's grasp-to-release time is about
// the simulated time, its release point inside the acceptability zone (at most 0.6 of the
// tolerance from the centre) for a success and 1.5 to 2.5 tolerances away for an error. The hand
// is the pinch of hand/postures.h placed as in ch3-exp*; the glove calibration is the nominal
// one capture uses without --calibration and world_from_transmitter is the identity, so that a
// replay through the emulators into `capture --fixtures` needs neither file.

#include "pbdvr/synth/ch6_devices.h"

#include <cmath>
#include <filesystem>
#include <numbers>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/devices/cyberglove_protocol.h"
#include "pbdvr/guidance/peg_in_hole.h"
#include "pbdvr/guidance/simulation.h"
#include "pbdvr/hand/hand_model.h"
#include "pbdvr/hand/postures.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/device_noise.h"
#include "pbdvr/synth/registry.h"
#include "pbdvr/task/demonstration.h"
#include "pbdvr/viewer/live.h"

namespace pbdvr::synth {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kCh6TableZ = 0.70;
constexpr double kCh6PegRadius = 0.012, kCh6PegHeight = 0.08;
constexpr double kCh6FirstId = 5.81;
constexpr int kCh6Attempts = 2;  // attempts of the first task written (keeps a replay short)

Isometry3d Ch6At(const Vector3d& p) {
  Isometry3d pose = Isometry3d::Identity();
  pose.translation() = p;
  return pose;
}

// Wrist key poses with the hand closure, blended by minimum jerk (as ch3-exp*).
struct Ch6Key {
  double t_s;
  Isometry3d receiver;
  double closure;
};

std::pair<Isometry3d, double> Ch6Sample(const std::vector<Ch6Key>& keys, double t) {
  if (t <= keys.front().t_s) return {keys.front().receiver, keys.front().closure};
  for (size_t i = 1; i < keys.size(); ++i) {
    if (t > keys[i].t_s) continue;
    const double u = (t - keys[i - 1].t_s) / (keys[i].t_s - keys[i - 1].t_s);
    const double s = u * u * u * (10 - 15 * u + 6 * u * u);
    Isometry3d out = Isometry3d::Identity();
    out.translation() =
        (1 - s) * keys[i - 1].receiver.translation() + s * keys[i].receiver.translation();
    out.linear() = Eigen::Quaterniond(keys[i - 1].receiver.linear())
                       .slerp(s, Eigen::Quaterniond(keys[i].receiver.linear()))
                       .toRotationMatrix();
    return {out, (1 - s) * keys[i - 1].closure + s * keys[i].closure};
  }
  return {keys.back().receiver, keys.back().closure};
}

Isometry3d Ch6Raised(const Isometry3d& p, double dz) {
  Isometry3d q = p;
  q.translation().z() += dz;
  return q;
}

// The attempts: reach the peg, pinch it, lift, carry above the release point, lower, hold,
// open, withdraw and go back above the peg's start (the environment puts the peg back).
std::vector<Ch6Key> Ch6Plan(const scene::Scene& scene, const std::vector<Vector3d>& releases,
                            const std::vector<double>& times_s, Rng& rng) {
  const hand::HandModel model;
  const auto& peg = scene.Require("peg", "ch6 plan");
  const Isometry3d pick = peg.world_from_object;
  const double grasp_dz = 0.5 * kCh6PegHeight - 0.02;
  const auto pinch = hand::PlacePinch(model, pick * Vector3d(0, 0, grasp_dz), Vector3d::UnitY(),
                                      2 * kCh6PegRadius, 0.001);
  const Isometry3d object_from_receiver = pick.inverse() * pinch.world_from_receiver;
  const double lift = 0.12;
  std::vector<Ch6Key> keys;
  double t = 0.0;
  auto add = [&](double duration, const Isometry3d& r, double c) {
    t += duration;
    keys.push_back({t, r, c});
  };
  const Isometry3d above_pick = Ch6Raised(pinch.world_from_receiver, lift);
  keys.push_back({0.0, Ch6Raised(above_pick, 0.05), 0.0});
  add(0.5, above_pick, 0.0);
  for (size_t k = 0; k < releases.size(); ++k) {
    const Isometry3d place = Ch6At(releases[k]) * object_from_receiver;
    const Isometry3d above_place = Ch6Raised(place, lift);
    add(rng.Uniform(0.6, 0.8), pinch.world_from_receiver, 0.0);
    add(rng.Uniform(0.5, 0.6), pinch.world_from_receiver, pinch.closure);
    add(0.2, pinch.world_from_receiver, pinch.closure);
    add(0.6, above_pick, pinch.closure);
    // Grasp to release takes about the simulated time: the carry gets what the rest leaves.
    add(std::max(0.8, times_s[k] - 2.2), above_place, pinch.closure);
    add(0.6, place, pinch.closure);
    add(0.3, place, pinch.closure);
    add(rng.Uniform(0.5, 0.6), place, 0.0);
    add(0.5, Ch6Raised(place, lift), 0.0);
    add(1.8, above_pick, 0.0);  // the peg is back at its start by then
    add(0.2, above_pick, 0.0);
  }
  return keys;
}

std::string WriteCh6Devices(const GeneratorRequest& r) {
  if (r.out.empty()) throw Error("ch6-devices: an output path is required (-o)");
  if (!r.overwrite && std::filesystem::exists(r.out)) {
    Fail("ch6-devices: {} exists (use --overwrite to replace it)", r.out);
  }
  guidance::SimulationOptions sim_options;
  sim_options.experiment = 1;
  sim_options.subjects = 1;
  sim_options.random_seed = r.random_seed;
  const auto sim = guidance::SimulateExperiment(sim_options);
  const auto& first = sim.trials.front();
  const scene::Scene scene = Ch6PegInHoleScene();
  const auto& box = scene.Require("container", "ch6-devices");
  const guidance::PegInHoleGeometry g{kCh6PegRadius, box.hole_radius_m, 1.0};
  Rng rng = Rng::Derive(r.random_seed, 606);
  std::vector<Vector3d> releases;
  std::vector<double> times;
  std::vector<bool> outcomes;
  for (const auto& trial : sim.trials) {
    if (trial.id != first.id || trial.fixture != first.fixture) break;
    if (static_cast<int>(releases.size()) == kCh6Attempts) break;
    const double angle = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    const double radius = trial.success ? g.Tolerance() * 0.6 * std::sqrt(rng.Uniform())
                                        : g.Tolerance() * rng.Uniform(1.5, 2.5);
    const double peg_z = box.world_from_object.translation().z() + 0.5 * box.size_m.z() +
                         0.5 * kCh6PegHeight + 0.005;  // just above the rim
    releases.push_back(box.world_from_object.translation() +
                       Vector3d(radius * std::cos(angle), radius * std::sin(angle), 0.0));
    releases.back().z() = peg_z;
    times.push_back(trial.time_s);
    outcomes.push_back(trial.success);
  }
  const std::vector<Ch6Key> keys = Ch6Plan(scene, releases, times, rng);

  AtomicPath out(r.out);
  const std::string subject = r.subject.empty() ? first.subject : r.subject;
  FastrakModel tracker_model;
  CyberGloveModel glove_model;
  {
    session::WriterOptions wo;
    wo.overwrite = true;
    auto w = session::SessionWriter::Create(out.temp_path(), wo);
    w->SetMeta("created_utc", "1970-01-01T00:00:00Z");  // the same seed gives the same bytes
    w->SetMeta("generator", "ch6-devices");
    w->SetMeta("seed", std::to_string(r.random_seed));
    w->SetMeta("subject", subject);
    w->SetMeta("experiment", "1");
    w->SetMeta("hand", "right");
    w->SetMeta("scene", scene.name);
    w->SetMeta("notes", fmt::format("synthetic: pbdvr synth ch6-devices (thesis 6.3, experiment "
                                    "1, I_D {}, fixture {}, first {} attempts)",
                                    first.id, first.fixture, releases.size()));
    const int64_t glove_id = w->AddDevice(
        {0, "glove", "CyberGlove 22", "synth", glove_model.rate_hz, R"({"sensors":22})"});
    const int64_t tracker_id = w->AddDevice(
        {0, "tracker", "FASTRAK", "synth", tracker_model.rate_hz, R"({"stations":[1]})"});
    // The nominal calibration `capture` decodes with when given no --calibration.
    const auto nominal = devices::cyberglove::Calibration::Default(22);
    std::vector<session::Calibration> calib;
    for (int s = 0; s < 22; ++s) calib.push_back({glove_id, s, nominal.offset[s], nominal.gain[s]});
    for (const auto& c : calib) w->AddCalibration(c);
    w->AddFrame({"transmitter", "world", Isometry3d::Identity()});
    for (const auto& o : scene::ToSessionObjects(scene)) w->AddObject(o);
    Rng noise = Rng::Derive(r.random_seed, 607);
    const double duration = keys.back().t_s;
    for (int64_t k = 0;; ++k) {
      const double t = k / tracker_model.rate_hz;
      if (t > duration) break;
      auto s = MeasureTracker(Ch6Sample(keys, t).first, static_cast<int64_t>(std::llround(t * 1e9)),
                              1, tracker_model, noise);
      s.device_id = tracker_id;
      w->AddTrackerSample(s);
    }
    for (int64_t k = 0;; ++k) {
      const double t = k / glove_model.rate_hz;
      if (t > duration) break;
      w->AddGloveSample(MeasureGlove(
          hand::GloveFromJoints(hand::PinchPosture(Ch6Sample(keys, t).second)),
          static_cast<int64_t>(std::llround(t * 1e9)), glove_id, calib, glove_model, noise));
    }
    w->Close();
  }
  // What the demonstration environment decides from these samples (as capture --fixtures).
  const session::SessionReader reader(out.temp_path());
  const hand::HandModelOptions hand_options;
  const auto frames =
      task::SessionHandFrames(reader, task::SessionWorldFromTransmitter(reader), hand_options);
  viewer::LiveSetup setup;
  setup.scene = task::SessionScene(reader, "");
  setup.fixtures = guidance::FixtureTaskOptions{};
  setup.fixtures->fixture = first.fixture;
  const auto grasping = scene::RunVirtualGrasping(Ch6GraspOptions(), *setup.scene,
                                                  hand::HandModel(hand_options), frames);
  const auto trial_events =
      guidance::FixtureEvents(viewer::LiveFixtureTask(setup), 0, grasping.events, grasping.poses);
  {
    auto w = session::SessionWriter::Append(out.temp_path());
    for (const auto& e : trial_events) w->AddEvent(e);
    for (const auto& e : grasping.events) w->AddEvent(e);
    for (const auto& p : grasping.poses) w->AddObjectPose(p);
    w->Close();
  }
  out.Commit();
  int wanted_successes = 0;
  for (bool s : outcomes) wanted_successes += s;
  return fmt::format(
      "ch6-devices: subject {}, I_D {} with fixture {}: {} attempts ({} meant to succeed), "
      "{:.1f} s of glove and tracker samples, {} grasps found, written to {}",
      subject, first.id, first.fixture, releases.size(), wanted_successes, keys.back().t_s,
      grasping.grasps, r.out);
}

}  // namespace

scene::Scene Ch6PegInHoleScene() {
  scene::Scene s;
  s.name = "ch6-peg-in-hole";
  s.source = s.name;
  s.objects.push_back(scene::MakeObject("table", scene::Role::kTable, scene::Shape::kPlane,
                                        {1.3, 0.6, 0.0}, Vector3d(0, 0, kCh6TableZ), "grey"));
  s.objects.push_back(scene::MakeObject("peg", scene::Role::kGraspable, scene::Shape::kCylinder,
                                        {kCh6PegRadius, kCh6PegRadius, kCh6PegHeight},
                                        Vector3d(-0.45, 0.0, kCh6TableZ + 0.5 * kCh6PegHeight),
                                        "blue"));
  scene::SceneObject box =
      scene::MakeObject("container", scene::Role::kContainer, scene::Shape::kContainer,
                        {0.10, 0.10, 0.08}, Vector3d(0.45, 0.0, kCh6TableZ + 0.04), "white");
  box.hole_radius_m = guidance::HoleRadiusForIndex(kCh6FirstId, kCh6PegRadius, 1.0);
  box.hole_depth_m = 0.06;
  s.objects.push_back(box);
  return s;
}

scene::GraspOptions Ch6GraspOptions() {
  scene::GraspOptions o;
  o.return_after_release_s = 1.0;
  return o;
}

std::vector<Generator> Ch6DevicesGenerators() {
  return {{"ch6-devices", "session",
           "thesis ch. 6: one experiment-1 subject's first peg-in-hole task (2 attempts) as "
           "glove and tracker samples, with the grasp and trial events the live environment "
           "finds in them (replay it into capture --fixtures)",
           [](const GeneratorRequest& r) { return WriteCh6Devices(r); }, /*sized=*/false,
           /*per_subject=*/true}};
}

}  // namespace pbdvr::synth
