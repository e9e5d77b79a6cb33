#pragma once
// Collision geometry of scene objects and hand segments as convex parts (boxes, cylinders,
// spheres, capsules), and the distance query between two parts (FCL, GJK/EPA with libccd),
// kept behind this header so that no FCL type leaks out. The robot module can reuse
// ConvexParts() for arm collision checks.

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
  double distance_m = 0.0;                            // negative: penetration depth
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
