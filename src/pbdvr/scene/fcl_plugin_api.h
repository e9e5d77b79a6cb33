#pragma once
// The FCL plugin's interface (pbdvr/core/plugin.h): libccd's GJK distance as FCL runs it, in
// libpbdvr_fcl.so, so that only processes that measure contacts load FCL and its libraries.

namespace pbdvr::scene {

// A primitive in FCL's own shape frame: kind as ConvexPart::Kind (box, cylinder, sphere,
// capsule); size as ConvexPart::size_m; world_from_shape a 4 x 4 column-major isometry.
struct GjkShape {
  int kind = 0;
  double size_m[3] = {0, 0, 0};
  double world_from_shape[16] = {};
};

struct FclApi {
  static constexpr const char* kName = "fcl";
  static constexpr int kAbi = 1;
  // GJK distance and witness points (world) of two separated shapes (`iterations`,
  // `tolerance`); false when they intersect (or GJK gave no answer), with the outputs unset.
  bool (*gjk_distance)(const GjkShape& a, const GjkShape& b, unsigned iterations, double tolerance,
                       double* distance_m, double point_a[3], double point_b[3]) = nullptr;
};

}  // namespace pbdvr::scene
