#pragma once
// Collision geometry of scene objects and hand segments as convex parts (boxes, cylinders,
// spheres, capsules), and the distance query between two parts, kept behind this header so
// that no FCL type leaks out. The robot module can reuse ConvexParts() for arm collision checks.
//
// Distance() runs FCL's libccd GJK only. Separated parts get its distance and witness points
// unchanged (GJK tolerance 1e-6 m). Intersecting parts never reach libccd's EPA, which asserts
// and aborts the process on nearly touching, coplanar contacts (FCL issues #322, #578; Debian
// builds it with asserts): their depth is the minimum over unit directions d of the overlap
// h_a(d) + h_b(-d) of the support functions (penetration.h). That minimum is exact to rounding
// for box-box (the 15 SAT axes), for any pair with a sphere or capsule whose centre or axis
// lies outside the other part, and for sphere and capsule cores inside a box; pairs with a
// cylinder are refined numerically from candidate axes and a 256-direction grid (to ~1e-10 m
// when the grid finds the basin of the global minimum, which the tests check analytically).

#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/hand/hand_model.h"
#include "pbdvr/scene/scene.h"

namespace pbdvr::scene {

struct ConvexPart {
  enum class Kind { kBox, kCylinder, kSphere, kCapsule };
  Kind kind = Kind::kBox;
  // box: full extents; cylinder: radius, -, height (axis z); sphere: radius;
  // capsule: radius, -, length of the axis segment along x from the frame origin.
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  Eigen::Isometry3d object_from_part = Eigen::Isometry3d::Identity();
  // Bounding sphere of the part in its own frame (centre and radius) for a cheap pre-check.
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  double bounding_radius_m = 0.0;
};

ConvexPart MakeBox(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& object_from_part);
ConvexPart MakeCylinder(double radius_m, double height_m,
                        const Eigen::Isometry3d& object_from_part);
ConvexPart MakeSphere(double radius_m, const Eigen::Isometry3d& object_from_part);
ConvexPart MakeCapsule(double radius_m, double length_m, const Eigen::Isometry3d& object_from_part);

// The parts of an object in its own frame. A container is its bottom slab and four walls
// around a square hole of side 2 * hole_radius (the square circumscribes the round hole, so
// hand and robot checks are conservative). The table is a 2 cm slab whose top is the plane
// (2 m x 2 m when unbounded).
std::vector<ConvexPart> ConvexParts(const SceneObject& object);
// A hand segment as a part in the world (capsule along the phalanx; the palm box).
ConvexPart HandSegmentPart(const hand::HandSegment& segment);

// Outward unit normal of a part's surface nearest to `point_part` (a point in the part frame).
Eigen::Vector3d SurfaceNormal(const ConvexPart& part, const Eigen::Vector3d& point_part);

struct PartDistance {
  double distance_m = 0.0;                            // negative: minus the penetration depth
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  // witness point on a (world)
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  // witness point on b (world)
};

// Signed distance and witness points between part a at world_from_a and part b at world_from_b.
PartDistance Distance(const ConvexPart& a, const Eigen::Isometry3d& world_from_a,
                      const ConvexPart& b, const Eigen::Isometry3d& world_from_b);

// Lower bound of the distance from the bounding spheres (never larger than the true distance).
double BoundingDistance(const ConvexPart& a, const Eigen::Isometry3d& world_from_a,
                        const ConvexPart& b, const Eigen::Isometry3d& world_from_b);

}  // namespace pbdvr::scene
