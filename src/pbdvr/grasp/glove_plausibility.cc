#include "pbdvr/grasp/glove_plausibility.h"

#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/error.h"

namespace pbdvr::grasp {
namespace {

constexpr const char* kHint =
    "if the file holds degrees, add --angle-units deg (or --no-plausibility-check to accept it)";

}  // namespace

void CheckGloveAnglesPlausible(const PostureSet& set) {
  for (int j = 0; j < kNumJointSlots; ++j) {
    if (!HasJoint(set.joints, j)) continue;
    const std::string joint(JointNames()[static_cast<size_t>(j)]);
    const Posture* lo = nullptr;
    const Posture* hi = nullptr;
    for (const Posture& p : set.postures) {
      const double a = p.angles_rad[static_cast<size_t>(j)];
      if (std::abs(a) > kMaxPlausibleAngleRad) {
        FailAt(set.source, p.source_line, joint,
               fmt::format("{:g} is no joint angle of a hand in radians (|angle| > {} rad); {}", a,
                           kMaxPlausibleAngleRad, kHint));
      }
      if (!lo || a < lo->angles_rad[static_cast<size_t>(j)]) lo = &p;
      if (!hi || a > hi->angles_rad[static_cast<size_t>(j)]) hi = &p;
    }
    if (!lo) continue;
    const double spread =
        hi->angles_rad[static_cast<size_t>(j)] - lo->angles_rad[static_cast<size_t>(j)];
    if (spread > kMaxPlausibleSpreadRad) {
      FailAt(set.source, hi->source_line, joint,
             fmt::format("values span {:.2f} rad (from {:g} at line {}), more than a full turn, "
                         "which only degrees explain; {}",
                         spread, lo->angles_rad[static_cast<size_t>(j)], lo->source_line, kHint));
    }
  }
}

}  // namespace pbdvr::grasp
