// Generators of thesis chapter 6 (virtual fixtures): ch6-exp1, ch6-exp2, ch6-exp3 write the
// trials CSV of the three peg-in-hole experiments (pbdvr::guidance::SimulateExperiment, the
// protocol and subject performance model documented in datasets/README.md); ch6-session writes
// one subject's experiment 1 as a session (grasp/release events, peg and container poses,
// fixture_on/off events) for `pbdvr fixtures trials`.

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/guidance/peg_in_hole.h"
#include "pbdvr/guidance/simulation.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/registry.h"

namespace pbdvr::synth {
namespace {

void CheckOut(const GeneratorRequest& r, const std::string& name) {
  if (r.out.empty()) throw Error(name + ": an output path is required (-o)");
  if (!r.overwrite && std::filesystem::exists(r.out)) {
    Fail("{}: {} exists (use --overwrite to replace it)", name, r.out);
  }
}

std::string WriteTrials(const GeneratorRequest& r, int experiment) {
  const std::string name = fmt::format("ch6-exp{}", experiment);
  CheckOut(r, name);
  guidance::SimulationOptions options;
  options.experiment = experiment;
  options.random_seed = r.random_seed;
  const auto result = guidance::SimulateExperiment(options);
  AtomicFile out(r.out);
  guidance::WriteTrialsCsv(out.stream(), result.trials);
  out.Commit();
  return fmt::format("{}: {} written to {}", name, result.summary, r.out);
}

Eigen::Isometry3d PoseAt(const Eigen::Vector3d& p) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = p;
  return pose;
}

// One subject of experiment 1 at its two easiest levels, as recorded by the demonstration
// environment. Release points are drawn to agree with each simulated outcome: inside the zone
// (uniform over its disc) for a success, 1 to 2.5 tolerances away for an error.
std::string WriteSession(const GeneratorRequest& r) {
  CheckOut(r, "ch6-session");
  guidance::SimulationOptions options;
  options.experiment = 1;
  options.subjects = 1;
  options.random_seed = r.random_seed;
  const auto sim = guidance::SimulateExperiment(options);
  const double peg_r = options.peg_radius_m;
  const Eigen::Vector3d start(0.0, 0.0, 0.05), hole_centre(guidance::kStartDistanceM, 0.0, 0.0);
  session::WriterOptions wo;
  wo.overwrite = r.overwrite;
  auto w = session::SessionWriter::Create(r.out, wo);
  const std::string subject = r.subject.empty() ? sim.trials.front().subject : r.subject;
  w->SetMeta("subject", subject);
  w->SetMeta("experiment", "1");
  w->SetMeta("notes", "synthetic: pbdvr synth ch6-session (thesis chapter 6, experiment 1)");
  w->AddObject({"peg", "graspable", "cylinder",
                fmt::format("{{\"radius\":{},\"height\":0.1}}", peg_r), PoseAt(start)});
  // The container's inner radius changes with the level: each trial_start names it.
  w->AddObject({"container", "container", "container",
                fmt::format("{{\"radius\":{},\"height\":0.08}}",
                            guidance::HoleRadiusForIndex(5.81, peg_r, 1.0)),
                PoseAt(hole_centre)});
  Rng rng = Rng::Derive(r.random_seed, 77);
  int64_t t = 1'000'000'000;
  int attempts = 0;
  std::tuple<double, std::string> task{-1.0, ""};
  for (const auto& trial : sim.trials) {
    if (trial.id > 6.23) break;
    const double hole = guidance::HoleRadiusForIndex(trial.id, peg_r, 1.0);
    const double tolerance = hole - peg_r;
    if (task != std::make_tuple(trial.id, trial.fixture)) {
      task = {trial.id, trial.fixture};
      w->AddEvent({t, "trial_start", "",
                   fmt::format("{{\"experiment\":1,\"fixture\":\"{}\",\"hole_radius_m\":{}}}",
                               trial.fixture, hole)});
      t += 500'000'000;
    }
    const double angle = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    const double radius = trial.success ? tolerance * std::sqrt(rng.Uniform()) * 0.999
                                        : tolerance * rng.Uniform(1.0, 2.5);
    const Eigen::Vector3d release =
        hole_centre + Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), 0.06);
    const int64_t duration = static_cast<int64_t>(std::llround(trial.time_s * 1e9));
    w->AddEvent({t, "grasp", "peg", "{}"});
    for (int k = 0; k <= 10; ++k) {
      const double s = k / 10.0;
      const double smooth = s * s * (3.0 - 2.0 * s);
      Eigen::Vector3d p = start + smooth * (release - start);
      p.z() += 0.12 * std::sin(std::numbers::pi * s);
      w->AddObjectPose({t + duration * k / 10, "peg", PoseAt(p)});
    }
    if (trial.success && trial.fixture != "none") {
      // The aid switches on while the peg is inside the zone, just before the release.
      w->AddEvent({t + duration - duration / 20, "fixture_on", "",
                   fmt::format("{{\"type\":\"{}\"}}", trial.fixture)});
      w->AddEvent(
          {t + duration + 1, "fixture_off", "", fmt::format("{{\"type\":\"{}\"}}", trial.fixture)});
    }
    w->AddEvent({t + duration, "release", "peg", "{}"});
    // The peg goes back to the start for the next attempt.
    w->AddObjectPose({t + duration + 300'000'000, "peg", PoseAt(start)});
    t += duration + 1'500'000'000;
    ++attempts;
  }
  w->Close();
  return fmt::format("ch6-session: subject {}, {} attempts at I_D 5.81 and 6.23 written to {}",
                     subject, attempts, r.out);
}

}  // namespace

std::vector<Generator> Ch6FixturesGenerators() {
  return {
      {"ch6-exp1", "csv",
       "thesis ch. 6 experiment 1: 20 subjects, peg-in-hole at I_D 5.81-7.81, alpha 1, four "
       "fixtures (trials CSV)",
       [](const GeneratorRequest& r) { return WriteTrials(r, 1); }},
      {"ch6-exp2", "csv",
       "thesis ch. 6 experiment 2: 10 subjects, I_D 4.81-6.81, larger acceptability zone "
       "(alpha 2) (trials CSV)",
       [](const GeneratorRequest& r) { return WriteTrials(r, 2); }},
      {"ch6-exp3", "csv",
       "thesis ch. 6 experiment 3: 20 subjects, I_D 4.81-6.23, combined fixtures, last step "
       "colour or sound (trials CSV)",
       [](const GeneratorRequest& r) { return WriteTrials(r, 3); }},
      {"ch6-session", "session",
       "one experiment-1 subject at I_D 5.81 and 6.23 as a session (grasp/release, poses, "
       "fixture events; --subject names the subject)",
       [](const GeneratorRequest& r) { return WriteSession(r); }, /*sized=*/false,
       /*per_subject=*/true},
  };
}

}  // namespace pbdvr::synth
