#pragma once
// Issue 14's inputs for the benchmarks: `count` demonstrations of `samples` samples on the
// three routes of ch4-exp4 in turn (A, B, C), via points jittered by 12 mm, each demo's
// generator derived from `seed` and its index.

#include <cstdint>
#include <vector>

#include "pbdvr/core/random.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/synth/ch4_learning.h"
#include "pbdvr/synth/motion.h"

namespace pbdvr::bench {

inline std::vector<session::Demonstration> Routes(int count, int samples, uint64_t seed = 11) {
  std::vector<session::Demonstration> out;
  const auto base = synth::Ch4Exp4Demos(1);
  synth::MotionOptions motion;
  motion.via_jitter_m = 0.012;
  for (int i = 0; i < count; ++i) {
    const auto& b = base[static_cast<size_t>(i % 3)];
    std::vector<Eigen::Vector3d> via;
    for (int k = 0; k < 5; ++k) via.push_back(b.position_m[k * (b.position_m.size() - 1) / 4]);
    Rng rng = Rng::Derive(seed, static_cast<uint64_t>(i));
    session::Demonstration d;
    d.source = "bench";
    d.index = i;
    for (const auto& s : synth::HumanMotionSamples(via, samples, motion, rng)) {
      d.t_s.push_back(s.t_s);
      d.position_m.push_back(s.position_m);
    }
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace pbdvr::bench
