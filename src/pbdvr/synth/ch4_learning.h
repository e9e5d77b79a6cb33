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
//             (wiggle_rate_hz 1.5, peak transverse amplitude 25 mm, 3 Hz, at least
//             kCh4Exp5MinWiggles = 3 of them: the Poisson process conditioned on N >= 3, so
//             that "the wiggly demonstration" always is; unconditioned, 10% of the draws had
//             none and 11% one, over 12 routes x 25 seeds).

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
// The fewest wiggles of ch4-exp5's demo 5 ("strong wiggles", plural, in the thesis).
inline constexpr int kCh4Exp5MinWiggles = 3;
// The ch4-exp5 demonstrations on any route (Ch4Exp5Demos is route B): five demos of 200
// samples through `via`, the fifth with the strong wiggles, at least `min_wiggles` of them
// (0: the plain Poisson process, which some seeds draw empty; the generator before issue 14).
std::vector<session::Demonstration> Ch4Exp5DemosOnRoute(uint64_t seed,
                                                        const std::vector<Eigen::Vector3d>& via,
                                                        int min_wiggles = kCh4Exp5MinWiggles);
// How many wiggles demo 5 of Ch4Exp5DemosOnRoute(seed, via, min_wiggles) drew.
int Ch4Exp5Wiggles(uint64_t seed, const std::vector<Eigen::Vector3d>& via,
                   int min_wiggles = kCh4Exp5MinWiggles);
// Via points of route shapes for robustness checks: 0, 1, 2 = routes A, B, C; any other
// number a random route over the table (start near x = 0, goal at x = 0.45-0.7 m, three inner
// via points 8 cm (SD) to the side of the straight line and 8-18 cm high), fixed by the number.
std::vector<Eigen::Vector3d> Ch4RouteShape(int shape);
// The route (0 = A, 1 = B, 2 = C) of each ch4-exp4 demo, indexed by id - 1.
const std::vector<int>& Ch4Exp4Routes();

}  // namespace pbdvr::synth
