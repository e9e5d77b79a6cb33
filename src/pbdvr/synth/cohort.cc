// `pbdvr synth cohort` (see cohort.h): a study of session files and its manifest.

#include "pbdvr/synth/cohort.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/options.h"
#include "pbdvr/core/random.h"
#include "pbdvr/guidance/peg_in_hole.h"
#include "pbdvr/guidance/simulation.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/ch5_grasp.h"
#include "pbdvr/synth/device_noise.h"
#include "pbdvr/synth/motion.h"
#include "pbdvr/synth/registry.h"

namespace pbdvr::synth {
namespace {

using session::SessionWriter;

constexpr const char* kKinds[3] = {"routes", "grasps", "fixtures"};
constexpr const char* kRouteNames[3] = {"A", "B", "C"};
// Synthetic sessions carry a fixed creation time so that the same seed gives the same bytes.
constexpr const char* kCreatedUtc = "1970-01-01T00:00:00Z";

Eigen::Isometry3d WorldAt(const Eigen::Vector3d& p) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = p;
  return pose;
}

int64_t Ns(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e9)); }

// The routes of thesis experiments 4-5 (ch4_learning.h): from (0, 0.1) to (0.6, 0.1) beside
// the box obstacle (A), between box and cylinder (B) or beside the cylinder (C).
std::vector<Eigen::Vector3d> CohortRouteVia(int route) {
  constexpr double kY[3] = {-0.14, 0.12, 0.38};
  const Eigen::Vector3d start(0.0, 0.1, 0.03), goal(0.6, 0.1, 0.03);
  const double y = kY[route], lift = route == 1 ? 0.16 : 0.12;
  return {start,
          {0.15, 0.5 * (start.y() + y), 0.10},
          {0.3, y, lift},
          {0.45, 0.5 * (goal.y() + y), 0.10},
          goal};
}

std::unique_ptr<SessionWriter> NewSession(const std::string& path, const CohortSession& s,
                                          const std::string& notes) {
  auto w = SessionWriter::Create(path);
  w->SetMeta("created_utc", kCreatedUtc);
  w->SetMeta("subject", s.subject);
  w->SetMeta("condition", s.condition);
  w->SetMeta("session", std::to_string(s.session));
  w->SetMeta("kind", s.kind);
  w->SetMeta("seed", std::to_string(s.seed));
  w->SetMeta("generator", "cohort");
  w->SetMeta("notes", notes);
  w->AddFrame({"transmitter", "world", Eigen::Isometry3d::Identity()});
  return w;
}

// Chapter 4: the receiver carries the box, so the tracker record is the object's pose.
void WriteRoutes(const std::string& path, const CohortSession& s, const CohortOptions& o,
                 Rng& rng) {
  auto w = NewSession(path, s, "synthetic cohort: pick-and-place demonstrations (thesis ch. 4)");
  const bool novice = s.condition == "novice";
  const FastrakModel fastrak;
  const int64_t dev = w->AddDevice({0, "tracker", "FASTRAK", "synth", fastrak.rate_hz,
                                    R"({"stations":[1],"note":"receiver carries the box"})"});
  w->AddObject({"small_box", "graspable", "box", R"({"x":0.04,"y":0.04,"z":0.04})",
                WorldAt(CohortRouteVia(0).front())});
  w->AddObject({"obstacle_box", "obstacle", "box", R"({"x":0.12,"y":0.12,"z":0.15})",
                WorldAt({0.3, 0.0, 0.075})});
  w->AddObject({"obstacle_cylinder", "obstacle", "cylinder", R"({"radius":0.05,"height":0.2})",
                WorldAt({0.3, 0.24, 0.1})});
  std::vector<int> routes;
  for (int r = 0; r < 3; ++r) routes.insert(routes.end(), o.demos_per_route, r);
  rng.Shuffle(routes);
  MotionOptions motion;
  motion.mean_speed_m_s = novice ? 0.20 : 0.25;
  motion.via_jitter_m = novice ? 0.020 : 0.012;
  motion.tremor_rms_m = novice ? 0.0008 : 0.0004;
  int64_t t0 = 0;
  for (size_t k = 0; k < routes.size(); ++k) {
    const auto truth =
        HumanMotionSamples(CohortRouteVia(routes[k]), o.samples_per_demo, motion, rng);
    int64_t first = 0, last = 0;
    for (size_t i = 0; i < truth.size(); ++i) {
      session::TrackerSample m =
          MeasureTracker(WorldAt(truth[i].position_m), t0 + Ns(truth[i].t_s), 1, fastrak, rng);
      m.device_id = dev;
      w->AddTrackerSample(m);
      Eigen::Isometry3d pose = m.transmitter_from_receiver();
      w->AddObjectPose({m.t_ns, "small_box", pose});
      if (i == 0) first = m.t_ns;
      last = m.t_ns;
    }
    const std::string data = Json{{"demo", k + 1}, {"route", kRouteNames[routes[k]]}}.dump();
    w->AddEvent({first, "trial_start", "", Json{{"trial", k + 1}}.dump()});
    w->AddEvent({first, "grasp", "small_box", data});
    w->AddEvent({last, "release", "small_box", data});
    w->AddEvent({last, "trial_end", "", "{}"});
    t0 = last + 1'000'000'000;
    if (k + 1 < routes.size()) w->AddGap({dev, last, t0, "between_trials"});
  }
  w->Close();
}

// Chapter 5: per trial a short approach (tracker), the hand closing on the object (glove),
// the contacts at the grasp and a labelled grasp event.
void WriteGrasps(const std::string& path, const CohortSession& s, const CohortOptions& o,
                 Rng& rng) {
  auto w = NewSession(path, s, "synthetic cohort: grasp trials (thesis ch. 5)");
  Ch5GraspModel model;
  model.trials_per_grasp = o.grasps_per_session;
  model.training_repetitions = 1;
  const Ch5GraspData data = MakeCh5GraspData(model, rng.NextU64());
  // e1 is drawn with the experienced skill, s01 with the inexperienced one.
  const std::string style = s.condition == "novice" ? "s01" : "e1";
  FastrakModel fastrak;
  fastrak.rate_hz = 60.0;
  CyberGloveModel cyber;
  cyber.rate_hz = 50.0;
  const int64_t glove_id =
      w->AddDevice({0, "glove", "CyberGlove 22", "synth", cyber.rate_hz, R"({"sensors":22})"});
  const int64_t tracker_id =
      w->AddDevice({0, "tracker", "FASTRAK", "synth", fastrak.rate_hz, R"({"stations":[1]})"});
  const auto calib = DefaultGloveCalibration(glove_id, grasp::kNumJoints);
  for (const auto& c : calib) w->AddCalibration(c);
  const Eigen::Vector3d object_m(0.40, 0.0, 0.05);
  w->AddObject({"object", "graspable", "sphere", R"({"radius":0.03})", WorldAt(object_m)});
  const Eigen::Vector3d grasp_m = object_m + Eigen::Vector3d(-0.02, 0.0, 0.06);
  const double approach_s = 0.5;
  int64_t t0 = 0;
  int trial = 0;
  for (const grasp::Posture& p : data.test.postures) {
    if (p.subject != style) continue;
    ++trial;
    const Eigen::Vector3d start = grasp_m + Eigen::Vector3d(-0.12, 0.05, 0.08);
    int64_t last = t0;
    for (double t = 0; t <= approach_s + 1e-9; t += 1.0 / fastrak.rate_hz) {
      const double f = t / approach_s, smooth = f * f * (3 - 2 * f);
      session::TrackerSample m =
          MeasureTracker(WorldAt(start + smooth * (grasp_m - start)), t0 + Ns(t), 1, fastrak, rng);
      m.device_id = tracker_id;
      w->AddTrackerSample(m);
      last = std::max(last, m.t_ns);
    }
    for (double t = 0; t <= approach_s + 1e-9; t += 1.0 / cyber.rate_hz) {
      const double f = std::clamp(t / approach_s, 0.0, 1.0), closure = f * f * (3 - 2 * f);
      std::vector<double> angles(grasp::kNumJoints);
      for (int j = 0; j < grasp::kNumJoints; ++j) angles[j] = closure * p.angles_rad[j];
      const auto g = MeasureGlove(angles, t0 + Ns(t), glove_id, calib, cyber, rng);
      w->AddGloveSample(g);
      last = std::max(last, g.t_ns);
    }
    const int64_t grasp_ns = last + 1'000'000;
    // The hand keeps the tracker's axes (identity orientation): hand frame = world frame.
    for (const auto& n : p.normals) {
      session::Contact c;
      c.t_ns = grasp_ns;
      c.object = "object";
      c.hand_part = n.part;
      c.point_world = object_m;
      c.normal_world = n.normal_hand;
      w->AddContact(c);
    }
    w->AddEvent({t0, "trial_start", "", Json{{"trial", trial}}.dump()});
    w->AddEvent({grasp_ns, "grasp", "object", Json{{"label", p.label}, {"trial", trial}}.dump()});
    w->AddEvent({grasp_ns + 300'000'000, "release", "object", "{}"});
    w->AddEvent({grasp_ns + 400'000'000, "trial_end", "", "{}"});
    const int64_t next = grasp_ns + 1'000'000'000;
    w->AddGap({tracker_id, last, next, "between_trials"});
    w->AddGap({glove_id, last, next, "between_trials"});
    t0 = next;
  }
  w->Close();
}

// Chapter 6: one experiment at its two easiest levels. Release points agree with each
// simulated outcome: inside the zone for a success, 1 to 2.5 tolerances out for an error.
void WriteFixtures(const std::string& path, const CohortSession& s, Rng& rng) {
  auto w = NewSession(path, s, "synthetic cohort: peg-in-hole trials (thesis ch. 6)");
  w->SetMeta("experiment", std::to_string(s.experiment));
  const double alpha = s.experiment == 1 ? 1.0 : 2.0;  // acceptability zone (thesis 6.3)
  guidance::SimulationOptions sim_options;
  sim_options.experiment = s.experiment;
  sim_options.subjects = s.experiment == 3 ? 2 : 1;  // experiment 3 splits its subjects in two
  sim_options.random_seed = rng.NextU64();
  const auto sim = guidance::SimulateExperiment(sim_options);
  const std::string& first_subject = sim.trials.front().subject;
  const double peg_r = sim_options.peg_radius_m;
  const Eigen::Vector3d start(0.0, 0.0, 0.05), hole(guidance::kStartDistanceM, 0.0, 0.0);
  w->AddObject({"peg", "graspable", "cylinder",
                fmt::format("{{\"radius\":{},\"height\":0.1}}", peg_r), WorldAt(start)});
  w->AddObject({"container", "container", "container",
                fmt::format("{{\"radius\":{},\"height\":0.08}}",
                            guidance::HoleRadiusForIndex(sim.trials.front().id, peg_r, alpha)),
                WorldAt(hole)});
  int64_t t = 1'000'000'000;
  std::pair<double, std::string> task{-1.0, ""};
  std::vector<double> levels;
  for (const auto& trial : sim.trials) {
    if (trial.subject != first_subject) continue;  // only the first
    if (std::find(levels.begin(), levels.end(), trial.id) == levels.end()) {
      if (levels.size() == 2) break;
      levels.push_back(trial.id);
    }
    const double hole_r = guidance::HoleRadiusForIndex(trial.id, peg_r, alpha);
    if (task != std::make_pair(trial.id, trial.fixture)) {
      task = {trial.id, trial.fixture};
      w->AddEvent({t, "trial_start", "",
                   Json{{"experiment", s.experiment},
                        {"fixture", trial.fixture},
                        {"alpha", alpha},
                        {"hole_radius_m", hole_r}}
                       .dump()});
      t += 500'000'000;
    }
    const double tolerance = hole_r - peg_r;
    const double angle = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    // The zone is alpha tolerances wide: errors land outside it.
    const double radius = trial.success ? tolerance * std::sqrt(rng.Uniform()) * 0.999
                                        : alpha * tolerance * rng.Uniform(1.001, 2.5);
    const Eigen::Vector3d release =
        hole + Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), 0.06);
    const int64_t duration = Ns(trial.time_s);
    w->AddEvent({t, "grasp", "peg", "{}"});
    for (int k = 0; k <= 10; ++k) {
      const double f = k / 10.0, smooth = f * f * (3.0 - 2.0 * f);
      Eigen::Vector3d p = start + smooth * (release - start);
      p.z() += 0.12 * std::sin(std::numbers::pi * f);
      w->AddObjectPose({t + duration * k / 10, "peg", WorldAt(p)});
    }
    if (trial.success && trial.fixture != "none") {
      const std::string type = Json{{"type", trial.fixture}}.dump();
      w->AddEvent({t + duration - duration / 20, "fixture_on", "", type});
      w->AddEvent({t + duration + 1, "fixture_off", "", type});
    }
    w->AddEvent({t + duration, "release", "peg", "{}"});
    w->AddObjectPose({t + duration + 300'000'000, "peg", WorldAt(start)});
    t += duration + 1'500'000'000;
  }
  w->Close();
}

CohortOptions CohortOptionsOf(const GeneratorRequest& request) {
  CohortOptions options;
  if (request.subjects > 0) options.subjects = request.subjects;
  if (request.sessions_per_subject > 0) options.sessions_per_subject = request.sessions_per_subject;
  options.random_seed = request.random_seed;
  return options;
}

std::string CheckCohortRequest(const GeneratorRequest& request) {
  return CohortOptionsOf(request).Check();
}

std::string RunCohortGenerator(const GeneratorRequest& request) {
  const CohortOptions options = CohortOptionsOf(request);
  if (auto why = options.Check(); !why.empty()) throw Error(why);
  return WriteCohort(options, request.out, request.overwrite);
}

}  // namespace

std::string CohortOptions::Check() const {
  if (subjects < 1 || subjects > 100000) return "cohort.subjects must be in 1..100000";
  if (sessions_per_subject < 1 || sessions_per_subject > 1000)
    return "cohort.sessions_per_subject must be in 1..1000";
  if (demos_per_route < 1 || demos_per_route > 100) return "cohort.demos_per_route must be 1..100";
  if (samples_per_demo < 10 || samples_per_demo > 100000)
    return "cohort.samples_per_demo must be in 10..100000";
  if (grasps_per_session < 1 || grasps_per_session > 100)
    return "cohort.grasps_per_session must be in 1..100";
  return "";
}

void CohortOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "subjects", &subjects, "number of subjects N");
  r.Add(section, "sessions_per_subject", &sessions_per_subject, "sessions per subject K");
  r.Add(section, "demos_per_route", &demos_per_route,
        "routes sessions: demonstrations per route A, B, C");
  r.Add(section, "samples_per_demo", &samples_per_demo,
        "routes sessions: tracker records per demonstration");
  r.Add(section, "grasps_per_session", &grasps_per_session,
        "grasps sessions: trials of each of the 11 grasps");
  r.Add(section, "random_seed", &random_seed, "seed of every draw");
}

std::vector<CohortSession> PlanCohort(const CohortOptions& options) {
  std::vector<CohortSession> out;
  const int width = std::max(2, static_cast<int>(std::to_string(options.subjects).size()));
  for (int i = 1; i <= options.subjects; ++i) {
    int fixture_sessions = 0;
    for (int j = 1; j <= options.sessions_per_subject; ++j) {
      CohortSession s;
      s.subject = fmt::format("s{:0{}d}", i, width);
      s.condition = i % 2 == 1 ? "experienced" : "novice";
      s.session = j;
      s.kind = kKinds[(i - 1 + j - 1) % 3];
      s.path = fmt::format("sessions/{}_{}_{}.db", s.subject, j, s.kind);
      if (s.kind == kKinds[2]) s.experiment = fixture_sessions++ % 3 + 1;
      // One stream per (subject, session), whatever N and K are.
      s.seed = Rng::DeriveU64(options.random_seed, (static_cast<uint64_t>(i) << 20) + j);
      out.push_back(s);
    }
  }
  return out;
}

std::string CohortManifestCsv(const std::vector<CohortSession>& sessions) {
  std::string csv = "path,subject,condition,session,kind,seed\n";
  for (const auto& s : sessions) {
    csv += fmt::format("{},{},{},{},{},{}\n", s.path, s.subject, s.condition, s.session, s.kind,
                       s.seed);
  }
  return csv;
}

std::string WriteCohort(const CohortOptions& options, const std::string& dir, bool overwrite) {
  if (auto why = options.Check(); !why.empty()) throw Error(why);
  if (dir.empty()) throw Error("synth cohort: an output folder is required (-o)");
  if (!overwrite && std::filesystem::exists(dir)) {
    Fail("synth cohort: {} exists (use --overwrite to replace it)", dir);
  }
  const auto sessions = PlanCohort(options);
  AtomicDir out(dir);
  int counts[3] = {0, 0, 0};
  for (const auto& s : sessions) {
    Rng rng(s.seed);
    const std::string path = out.Path(s.path);
    if (s.kind == kKinds[0]) {
      WriteRoutes(path, s, options, rng);
      ++counts[0];
    } else if (s.kind == kKinds[1]) {
      WriteGrasps(path, s, options, rng);
      ++counts[1];
    } else {
      WriteFixtures(path, s, rng);
      ++counts[2];
    }
  }
  WriteFileAtomic(out.Path("manifest.csv"), CohortManifestCsv(sessions));
  out.Commit();
  return fmt::format(
      "cohort: {} subjects x {} sessions ({} routes, {} grasps, {} fixtures) written to {}",
      options.subjects, options.sessions_per_subject, counts[0], counts[1], counts[2], dir);
}

std::vector<Generator> CohortGenerators() {
  Generator g{"cohort", "folder",
              "a study for the batch workflow: N subjects x K sessions mixing ch4 routes, ch5 "
              "grasps and ch6 trials, with manifest.csv (--subjects, --sessions-per-subject)",
              RunCohortGenerator};
  g.sized = true;
  g.check = CheckCohortRequest;
  return {g};
}

}  // namespace pbdvr::synth
