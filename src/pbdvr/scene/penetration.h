#pragma once
// Penetration depth of two intersecting convex parts without EPA (see geometry.h for why):
// the depth is the minimum over unit directions d of the overlap h_a(d) + h_b(-d) of the
// parts' support functions (world frame), the shortest translation that separates them.

#include <Eigen/Geometry>

#include "pbdvr/scene/geometry.h"

namespace pbdvr::scene {

// Signed distance (-depth; positive only if the parts are in fact apart by a hair that GJK
// called contact) and support points: point_a is a's point deepest into b, point_b b's
// point deepest into a. Exact (to rounding) when neither part is a cylinder; with a cylinder
// the minimum is refined from candidate axes and a direction grid (see penetration.cc).
PartDistance PenetrationDistance(const ConvexPart& a, const Eigen::Isometry3d& world_from_a,
                                 const ConvexPart& b, const Eigen::Isometry3d& world_from_b);

}  // namespace pbdvr::scene
