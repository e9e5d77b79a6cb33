#pragma once
// Thesis 3.1.6 experiments over many seeds: each synthetic session, recognised from its glove
// and tracker data alone (virtual grasping recomputed), must give its ground-truth task list
// (meta ground_truth_tasks) with no issue. Shared by the unit test (seeds 1..20) and the slow
// one (seeds 1..100).

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "pbdvr/core/json.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/registry.h"
#include "pbdvr/task/demonstration.h"
#include "pbdvr/task/recognition.h"
#include "testing/temp_dir.h"

namespace pbdvr::synth::testing {

// Empty when the session of `experiment` ("ch3-exp2") and `seed` is recognised as its ground
// truth; else what went wrong, in one line.
inline std::string Ch3Mismatch(const std::string& experiment, uint64_t seed) {
  const std::string path = pbdvr::testing::SuiteTempPath(
      "ch3-seeds", "seeds_" + experiment + "_" + std::to_string(seed) + ".db");
  std::filesystem::remove(path);
  GeneratorRequest req;
  req.random_seed = seed;
  req.out = path;
  FindGenerator(experiment).run(req);
  const Json truth = Json::parse(session::SessionReader(path).Meta().at("ground_truth_tasks"));
  task::LoadOptions load;
  load.recompute = true;
  load.grasp.snap_fixture = experiment == "ch3-exp3";  // the experiment's visual fixture
  const auto loaded = task::LoadDemonstration(path, load);
  const auto r = task::RecogniseTasks({}, loaded.demo);
  std::filesystem::remove(path);
  std::string got;
  for (const auto& t : r.tasks) {
    got += fmt::format(" {}({}{}{})", task::TaskTypeName(t.type), t.object,
                       t.target.empty() ? "" : ", ", t.target);
  }
  std::string want;
  for (const auto& t : truth) {
    const std::string target = t["target"];
    want += fmt::format(" {}({}{}{})", std::string(t["type"]), std::string(t["object"]),
                        target.empty() ? "" : ", ", target);
  }
  std::string issues;
  for (const auto& i : r.issues) issues += " | " + i.message;
  if (got == want && issues.empty()) return {};
  return fmt::format("{} seed {}: recognised{} instead of{}{} ({})", experiment, seed, got, want,
                     issues, loaded.grasping ? loaded.grasping->summary : "");
}

// Every seed in [first, last] of every ch3 assembly experiment, on all cores.
inline void ExpectCh3SeedsRecognised(uint64_t first, uint64_t last) {
  std::vector<std::string> cases;
  for (const char* e : {"ch3-exp1", "ch3-exp2", "ch3-exp3"}) {
    for (uint64_t s = first; s <= last; ++s) cases.push_back(fmt::format("{} {}", e, s));
  }
  std::vector<std::string> problems(cases.size());
  ParallelFor(cases.size(), [&](size_t i) {
    const auto space = cases[i].find(' ');
    problems[i] = Ch3Mismatch(cases[i].substr(0, space), std::stoull(cases[i].substr(space + 1)));
  });
  for (const auto& p : problems) {
    if (!p.empty()) ADD_FAILURE() << p;
  }
}

}  // namespace pbdvr::synth::testing
