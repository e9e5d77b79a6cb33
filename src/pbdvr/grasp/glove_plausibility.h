#pragma once
// Are these glove angles radians of a hand? Gloves and their exports differ in sign conventions
// and zero points (raw CyberGlove flexion reaches -2.5 rad), so the test is deliberately loose:
// it refuses only what no hand's joint in radians can be, which is what degrees (or a wrong
// column) look like:
//   - a magnitude above kMaxPlausibleAngleRad (3.5 rad, pi plus a margin for raw readings);
//   - a joint whose values span more than a full turn (2 pi) over the set.
// The error names the file, line and joint and suggests --angle-units deg;
// --no-plausibility-check accepts the data as it is.

#include <numbers>

#include "pbdvr/grasp/postures.h"

namespace pbdvr::grasp {

inline constexpr double kMaxPlausibleAngleRad = 3.5;
inline constexpr double kMaxPlausibleSpreadRad = 2.0 * std::numbers::pi;

// Throws pbdvr::Error for the first implausible value of the set's joints.
void CheckGloveAnglesPlausible(const PostureSet& set);

}  // namespace pbdvr::grasp
