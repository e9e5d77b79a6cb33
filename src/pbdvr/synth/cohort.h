#pragma once
// `pbdvr synth cohort`: a whole synthetic study for the batch workflow (workflow/) and its
// tests and benchmarks. N subjects, K sessions each; every session file is one sitting of one
// kind, the kinds taking turns per subject (and shifted between subjects, so that even K = 1
// mixes them):
//   routes    chapter 4: pick-and-place demonstrations of a small box around the box and
//             cylinder obstacles of experiments 4-5, along routes A, B and C (two each, in
//             random order), measured by the FASTRAK model (object poses + grasp/release)
//   grasps    chapter 5: the 11 grasps of figure 5.2, `grasps_per_session` trials of each in
//             random order, drawn by the chapter-5 posture and contact model (glove samples
//             through the CyberGlove model, contacts, grasp events with label and trial)
//   fixtures  chapter 6: one experiment's protocol at its two easiest levels, drawn by the
//             subject performance model (trial_start, peg grasp/release, poses); a subject's
//             1st, 2nd, 3rd fixtures sessions are experiments 1, 2, 3 (then 1 again), so that
//             a subject's sessions hold different tasks for K <= 9
// Subjects alternate between the conditions "experienced" (odd) and "novice" (even): novices
// move with more tremor and via-point scatter, and grasp with the inexperienced skill of the
// chapter-5 model.
//
// Output folder (written as a whole, atomically):
//   manifest.csv  path,subject,condition,session,kind,seed  (path relative to the folder)
//   sessions/<subject>_<session>_<kind>.db
// Same options, same bytes: each session draws from its own stream of the seed, so changing N
// or K does not change the sessions both cohorts share.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::synth {

struct CohortOptions {
  int subjects = 4;              // N, subjects s01, s02, ...
  int sessions_per_subject = 3;  // K, sessions per subject
  int demos_per_route = 2;       // routes sessions: demonstrations per route (A, B, C)
  int samples_per_demo = 160;    // routes sessions: tracker records per demonstration
  int grasps_per_session = 2;    // grasps sessions: trials of each of the 11 grasps
  uint64_t random_seed = 1;      // every draw of every session derives from it

  std::string Check() const;  // empty when valid
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct CohortSession {
  std::string path;       // relative to the cohort folder: sessions/s01_1_routes.db
  std::string subject;    // s01
  std::string condition;  // experienced | novice
  int session = 1;        // 1..K within the subject
  std::string kind;       // routes | grasps | fixtures
  uint64_t seed = 0;      // the session's own stream (informational)
  int experiment = 0;     // fixtures: the chapter-6 experiment 1..3 (0 for other kinds)
};

// The sessions a cohort holds, in manifest order (subject, then session), without writing.
std::vector<CohortSession> PlanCohort(const CohortOptions& options);
// The manifest CSV text of `sessions` (header path,subject,condition,session,kind,seed).
std::string CohortManifestCsv(const std::vector<CohortSession>& sessions);

// Writes the cohort folder `dir` atomically (an existing folder is an error unless overwrite).
// Returns a one-line summary.
std::string WriteCohort(const CohortOptions& options, const std::string& dir, bool overwrite);

}  // namespace pbdvr::synth
