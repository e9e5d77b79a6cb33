#pragma once
// Small builders for grasp tests.

#include <string>

#include "pbdvr/core/random.h"
#include "pbdvr/grasp/postures.h"

namespace pbdvr::grasp::testing {

// A posture of the 22-sensor layout with `value` on every joint (index_abduction 0).
inline Posture MakePosture(const std::string& subject, int trial, int label, double value) {
  Posture p;
  p.subject = subject;
  p.trial = trial;
  p.label = label;
  p.angles_rad.fill(value);
  p.angles_rad[kNumJoints] = 0.0;
  return p;
}

// Random labelled postures: class c centred at c * 0.1 on every joint plus noise.
inline PostureSet RandomSet(uint64_t seed, int per_class, double noise,
                            const std::string& subject) {
  Rng rng(seed);
  PostureSet set;
  set.source = "random";
  int trial = 0;
  for (int c = 1; c <= kNumGrasps; ++c) {
    for (int k = 0; k < per_class; ++k) {
      Posture p = MakePosture(subject, ++trial, c, 0.0);
      for (int j = 0; j < kNumJoints; ++j) p.angles_rad[j] = 0.1 * c + rng.Normal(0.0, noise);
      set.postures.push_back(p);
    }
  }
  return set;
}

}  // namespace pbdvr::grasp::testing
