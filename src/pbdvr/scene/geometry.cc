#include "pbdvr/scene/geometry.h"

#include <cmath>

#include "pbdvr/core/plugin.h"
#include "pbdvr/scene/fcl_plugin_api.h"
#include "pbdvr/scene/penetration.h"

namespace pbdvr::scene {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// FCL capsules lie along z centred at the origin; pbdvr capsules run along x from the origin.
Isometry3d CapsuleFrame(double length_m) {
  Isometry3d m = Isometry3d::Identity();
  m.translation() = Vector3d(0.5 * length_m, 0.0, 0.0);
  m.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()).toRotationMatrix();
  return m;
}

// A part as the FCL plugin takes it, posed by world_from_shape (FCL's own shape frame, which
// ShapeFrame gives: it differs from the part's for capsules).
GjkShape FclShape(const ConvexPart& p, const Isometry3d& world_from_shape) {
  GjkShape s;
  s.kind = static_cast<int>(p.kind);
  for (int i = 0; i < 3; ++i) s.size_m[i] = p.size_m[i];
  Eigen::Map<Eigen::Matrix4d>(s.world_from_shape) = world_from_shape.matrix();
  return s;
}

Isometry3d ShapeFrame(const ConvexPart& p) {
  return p.kind == ConvexPart::Kind::kCapsule ? CapsuleFrame(p.size_m.z()) : Isometry3d::Identity();
}

ConvexPart Finish(ConvexPart p) {
  switch (p.kind) {
    case ConvexPart::Kind::kBox:
      p.bounding_radius_m = 0.5 * p.size_m.norm();
      break;
    case ConvexPart::Kind::kCylinder:
      p.bounding_radius_m = std::hypot(p.size_m.x(), 0.5 * p.size_m.z());
      break;
    case ConvexPart::Kind::kSphere:
      p.bounding_radius_m = p.size_m.x();
      break;
    case ConvexPart::Kind::kCapsule:
      p.centre_m = Vector3d(0.5 * p.size_m.z(), 0.0, 0.0);
      p.bounding_radius_m = 0.5 * p.size_m.z() + p.size_m.x();
      break;
  }
  return p;
}

}  // namespace

ConvexPart MakeBox(const Vector3d& size_m, const Isometry3d& object_from_part) {
  ConvexPart p;
  p.kind = ConvexPart::Kind::kBox;
  p.size_m = size_m;
  p.object_from_part = object_from_part;
  return Finish(p);
}

ConvexPart MakeCylinder(double radius_m, double height_m, const Isometry3d& object_from_part) {
  ConvexPart p;
  p.kind = ConvexPart::Kind::kCylinder;
  p.size_m = Vector3d(radius_m, radius_m, height_m);
  p.object_from_part = object_from_part;
  return Finish(p);
}

ConvexPart MakeSphere(double radius_m, const Isometry3d& object_from_part) {
  ConvexPart p;
  p.kind = ConvexPart::Kind::kSphere;
  p.size_m = Vector3d::Constant(radius_m);
  p.object_from_part = object_from_part;
  return Finish(p);
}

ConvexPart MakeCapsule(double radius_m, double length_m, const Isometry3d& object_from_part) {
  ConvexPart p;
  p.kind = ConvexPart::Kind::kCapsule;
  p.size_m = Vector3d(radius_m, radius_m, length_m);
  p.object_from_part = object_from_part;
  return Finish(p);
}

std::vector<ConvexPart> ConvexParts(const SceneObject& o) {
  const Isometry3d id = Isometry3d::Identity();
  auto at = [](double x, double y, double z) {
    Isometry3d m = Isometry3d::Identity();
    m.translation() = Vector3d(x, y, z);
    return m;
  };
  switch (o.shape) {
    case Shape::kBox:
      return {MakeBox(o.size_m, id)};
    case Shape::kCylinder:
      return {MakeCylinder(o.size_m.x(), o.size_m.z(), id)};
    case Shape::kSphere:
      return {MakeSphere(o.size_m.x(), id)};
    case Shape::kPlane: {
      const double x = o.size_m.x() > 0 ? o.size_m.x() : 2.0;
      const double y = o.size_m.y() > 0 ? o.size_m.y() : 2.0;
      return {MakeBox(Vector3d(x, y, 0.02), at(0, 0, -0.01))};
    }
    case Shape::kContainer: {
      const double hx = 0.5 * o.size_m.x(), hy = 0.5 * o.size_m.y(), hz = 0.5 * o.size_m.z();
      const double r = o.hole_radius_m, d = o.hole_depth_m;
      const double base_h = o.size_m.z() - d;
      std::vector<ConvexPart> parts;
      parts.push_back(
          MakeBox(Vector3d(o.size_m.x(), o.size_m.y(), base_h), at(0, 0, -hz + 0.5 * base_h)));
      const double zc = hz - 0.5 * d;
      // Walls along x (full length) on both y sides of the hole, then along y between them.
      parts.push_back(MakeBox(Vector3d(o.size_m.x(), hy - r, d), at(0, 0.5 * (hy + r), zc)));
      parts.push_back(MakeBox(Vector3d(o.size_m.x(), hy - r, d), at(0, -0.5 * (hy + r), zc)));
      parts.push_back(MakeBox(Vector3d(hx - r, 2 * r, d), at(0.5 * (hx + r), 0, zc)));
      parts.push_back(MakeBox(Vector3d(hx - r, 2 * r, d), at(-0.5 * (hx + r), 0, zc)));
      return parts;
    }
  }
  return {};
}

ConvexPart HandSegmentPart(const hand::HandSegment& s) {
  if (s.is_capsule()) return MakeCapsule(s.radius_m, s.length_m, s.world_from_segment);
  return MakeBox(s.box_size_m, s.world_from_segment);
}

Vector3d SurfaceNormal(const ConvexPart& part, const Vector3d& p) {
  switch (part.kind) {
    case ConvexPart::Kind::kBox: {
      // The face nearest to the point (inside or on the surface), or for points outside the
      // box the direction of the largest excess, which is the face the point projects onto.
      const Vector3d h = 0.5 * part.size_m;
      int best = 0;
      double best_gap = 1e300;
      for (int i = 0; i < 3; ++i) {
        const double gap = h(i) - std::abs(p(i));
        if (gap < best_gap) best_gap = gap, best = i;
      }
      Vector3d n = Vector3d::Zero();
      n(best) = p(best) >= 0 ? 1.0 : -1.0;
      return n;
    }
    case ConvexPart::Kind::kCylinder: {
      const double r = part.size_m.x(), hh = 0.5 * part.size_m.z();
      const double rho = std::hypot(p.x(), p.y());
      const double radial_gap = r - rho, axial_gap = hh - std::abs(p.z());
      if (axial_gap < radial_gap || rho < 1e-12) return Vector3d(0, 0, p.z() >= 0 ? 1.0 : -1.0);
      return Vector3d(p.x() / rho, p.y() / rho, 0.0);
    }
    case ConvexPart::Kind::kSphere:
      return p.norm() > 1e-12 ? Vector3d(p.normalized()) : Vector3d::UnitZ();
    case ConvexPart::Kind::kCapsule: {
      const double t = std::clamp(p.x(), 0.0, part.size_m.z());
      const Vector3d d = p - Vector3d(t, 0, 0);
      return d.norm() > 1e-12 ? Vector3d(d.normalized()) : Vector3d::UnitZ();
    }
  }
  return Vector3d::UnitZ();
}

PartDistance Distance(const ConvexPart& a, const Isometry3d& world_from_a, const ConvexPart& b,
                      const Isometry3d& world_from_b) {
  // libccd's GJK alone, exactly as fcl::distance runs it for separated primitives (1000
  // iterations, tolerance 1e-6); it reports -1 for intersecting parts, whose depth is ours.
  constexpr unsigned kIterations = 1000;
  constexpr double kTolerance = 1e-6;
  PartDistance d;
  if (Plugin<FclApi>().gjk_distance(
          FclShape(a, world_from_a * ShapeFrame(a)), FclShape(b, world_from_b * ShapeFrame(b)),
          kIterations, kTolerance, &d.distance_m, d.point_a.data(), d.point_b.data())) {
    return d;
  }
  return PenetrationDistance(a, world_from_a, b, world_from_b);
}

double BoundingDistance(const ConvexPart& a, const Isometry3d& world_from_a, const ConvexPart& b,
                        const Isometry3d& world_from_b) {
  const Vector3d ca = world_from_a * a.centre_m, cb = world_from_b * b.centre_m;
  return (ca - cb).norm() - a.bounding_radius_m - b.bounding_radius_m;
}

}  // namespace pbdvr::scene
