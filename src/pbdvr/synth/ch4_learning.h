#pragma once
// Synthetic demonstrations for thesis experiments 4 and 5 (section 4.4), shared by the
// generators `ch4-exp4` / `ch4-exp5` and the thesis report.
//
// Workspace (world frame, metres; table plane z = 0): the object is carried from
// (0, 0.1, 0.03) to (0.6, 0.1, 0.03) past a box obstacle (centre (0.3, 0.0), 0.12 x 0.12 x
// 0.15 m) and a cylinder obstacle (centre (0.3, 0.24), radius 0.05 m, height 0.2 m).
// Routes (via points at x = 0.15, 0.3, 0.45, lifted to 0.12-0.16 m):
//   A  right of the box        (y = -0.14)
//   B  between box and cylinder (y = 0.12)
//   C  left of the cylinder     (y = 0.38)
// Each demonstration: pbdvr::synth::HumanMotionSamples (minimum-jerk time law, speed varying
// between demos, 8-12 Hz tremor, via points jittered by via_jitter_m) measured through the
// FASTRAK model (0.8 mm RMS noise, 0.4 mm resolution).
//   ch4-exp4: 12 demos of 159 samples; routes A = {1, 6, 8, 10, 12}, B = {2, 5, 11},
//             C = {3, 4, 7, 9} (the memberships of thesis table 4.1).
//   ch4-exp5: 5 demos of 200 samples along route B; demo 5 with strong involuntary wiggles
//             (wiggle_rate_hz 1.5, amplitude 25 mm).

#include <cstdint>
#include <vector>

#include "pbdvr/session/demos.h"

namespace pbdvr::synth {

struct Ch4Scene {
  Eigen::Vector3d start_m{0.0, 0.1, 0.03};
  Eigen::Vector3d goal_m{0.6, 0.1, 0.03};
  Eigen::Vector3d box_center_m{0.3, 0.0, 0.075};
  Eigen::Vector3d box_size_m{0.12, 0.12, 0.15};
  Eigen::Vector3d cylinder_center_m{0.3, 0.24, 0.1};
  double cylinder_radius_m = 0.05;
  double cylinder_height_m = 0.2;
};

// Demo ids 1..12 (ch4-exp4) and 1..5 (ch4-exp5); deterministic given the seed.
std::vector<session::Demonstration> Ch4Exp4Demos(uint64_t seed);
std::vector<session::Demonstration> Ch4Exp5Demos(uint64_t seed);
// The route (0 = A, 1 = B, 2 = C) of each ch4-exp4 demo, indexed by id - 1.
const std::vector<int>& Ch4Exp4Routes();

}  // namespace pbdvr::synth
