// Penetration depths of intersecting parts (our support-function minimum, no EPA) against
// analytic references and a brute-force separating-axis test; separated pairs against FCL.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/distance.h>

#include "pbdvr/core/random.h"
#include "pbdvr/scene/geometry.h"

namespace pbdvr::scene {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d Pose(const Vector3d& t, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  Isometry3d m = Isometry3d::Identity();
  m.linear() = q.normalized().toRotationMatrix();
  m.translation() = t;
  return m;
}

// A uniformly random rotation: a normalised 4-vector of standard normals, drawn one per
// statement so that every compiler makes the same rotations.
Eigen::Quaterniond RandomRotation(Rng& rng) {
  const double w = rng.Normal();
  const Vector3d xyz = rng.NormalVector3();
  return Eigen::Quaterniond(w, xyz.x(), xyz.y(), xyz.z()).normalized();
}

// Penetration depth of two boxes by brute force over the 15 separating axes (vertices
// projected on each axis); negative if some axis separates them.
double SatDepth(const Vector3d& size_a, const Isometry3d& wa, const Vector3d& size_b,
                const Isometry3d& wb) {
  auto vertices = [](const Vector3d& size, const Isometry3d& w) {
    std::array<Vector3d, 8> v;
    for (int i = 0; i < 8; ++i) {
      v[i] = w * Vector3d((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                          (i & 4 ? 0.5 : -0.5) * size.z());
    }
    return v;
  };
  const auto va = vertices(size_a, wa), vb = vertices(size_b, wb);
  std::vector<Vector3d> axes;
  for (int i = 0; i < 3; ++i) {
    axes.push_back(wa.linear().col(i));
    axes.push_back(wb.linear().col(i));
    for (int j = 0; j < 3; ++j) {
      const Vector3d c = wa.linear().col(i).cross(wb.linear().col(j));
      if (c.norm() > 1e-6) axes.push_back(c.normalized());
    }
  }
  double depth = 1e300;
  for (const Vector3d& ax : axes) {
    double min_a = 1e300, max_a = -1e300, min_b = 1e300, max_b = -1e300;
    for (const Vector3d& p : va)
      min_a = std::min(min_a, p.dot(ax)), max_a = std::max(max_a, p.dot(ax));
    for (const Vector3d& p : vb)
      min_b = std::min(min_b, p.dot(ax)), max_b = std::max(max_b, p.dot(ax));
    depth = std::min(depth, std::min(max_a - min_b, max_b - min_a));
  }
  return depth;
}

// The witness points: each on its own part's surface, b's point pushed by the depth along
// the separating direction from a's.
void ExpectWitnessConsistent(const PartDistance& d) {
  EXPECT_NEAR((d.point_a - d.point_b).norm(), -d.distance_m, 1e-9);
}

TEST(Penetration, SphereSphere) {
  const ConvexPart a = MakeSphere(0.03, Isometry3d::Identity());
  const ConvexPart b = MakeSphere(0.02, Isometry3d::Identity());
  const Vector3d dir = Vector3d(1, -2, 0.5).normalized();
  for (double gap : {0.04, 0.01, 0.001}) {
    const PartDistance d =
        Distance(a, Pose(Vector3d(0.1, 0, 0)), b, Pose(Vector3d(0.1, 0, 0) + gap * dir));
    EXPECT_NEAR(d.distance_m, gap - 0.05, 1e-12);
    EXPECT_NEAR((d.point_a - (Vector3d(0.1, 0, 0) + 0.03 * dir)).norm(), 0.0, 1e-12);
    ExpectWitnessConsistent(d);
  }
}

TEST(Penetration, SphereInsideAndAtAnEdgeOfABox) {
  const ConvexPart box = MakeBox(Vector3d(0.1, 0.2, 0.3), Isometry3d::Identity());
  const ConvexPart ball = MakeSphere(0.02, Isometry3d::Identity());
  // Centre 4 mm inside the +x face, deeper from every other face: depth 20 + 4 mm along x.
  const PartDistance inside =
      Distance(box, Pose(Vector3d::Zero()), ball, Pose(Vector3d(0.046, 0.03, -0.05)));
  EXPECT_NEAR(inside.distance_m, -0.024, 1e-12);
  EXPECT_NEAR(inside.point_a.x(), 0.05, 1e-12);
  EXPECT_NEAR(inside.point_b.x(), 0.026, 1e-12);
  // Centre outside the +x,+y edge by 3 mm and 4 mm (5 mm away): depth 20 - 5 mm.
  const PartDistance edge =
      Distance(ball, Pose(Vector3d(0.053, 0.104, 0.0)), box, Pose(Vector3d::Zero()));
  EXPECT_NEAR(edge.distance_m, -0.015, 1e-12);
  EXPECT_NEAR((edge.point_b - Vector3d(0.05, 0.1, 0.0)).norm(), 0.0, 1e-12);
  ExpectWitnessConsistent(edge);
}

TEST(Penetration, AxisAlignedBoxes) {
  const ConvexPart a = MakeBox(Vector3d(0.2, 0.1, 0.1), Isometry3d::Identity());
  const ConvexPart b = MakeBox(Vector3d(0.1, 0.1, 0.1), Isometry3d::Identity());
  // Overlaps 15, 7 and 30 mm along x, y, z: the depth is the smallest, along y.
  const PartDistance d =
      Distance(a, Pose(Vector3d::Zero()), b, Pose(Vector3d(0.135, 0.093, -0.07)));
  EXPECT_NEAR(d.distance_m, -0.007, 1e-12);
  ExpectWitnessConsistent(d);
  // Coplanar, exactly stacked faces (touching): depth 0, and no abort.
  const PartDistance touch = Distance(a, Pose(Vector3d::Zero()), b, Pose(Vector3d(0.02, 0.0, 0.1)));
  EXPECT_NEAR(touch.distance_m, 0.0, 1e-9);
}

TEST(Penetration, RotatedBoxesMatchBruteForceSat) {
  Rng rng(7);
  int intersecting = 0;
  for (int i = 0; i < 300; ++i) {
    const Vector3d size_a = rng.UniformVector3(0.02, 0.15);
    const Vector3d size_b = rng.UniformVector3(0.02, 0.15);
    const Vector3d ta = rng.UniformVector3(-0.06, 0.06);
    const Isometry3d wa = Pose(ta, RandomRotation(rng));
    const Vector3d tb = rng.UniformVector3(-0.06, 0.06);
    const Isometry3d wb = Pose(tb, RandomRotation(rng));
    const double depth = SatDepth(size_a, wa, size_b, wb);
    if (depth < 1e-4) continue;  // separated or grazing: GJK's business
    ++intersecting;
    const PartDistance d = Distance(MakeBox(size_a, Isometry3d::Identity()), wa,
                                    MakeBox(size_b, Isometry3d::Identity()), wb);
    EXPECT_NEAR(d.distance_m, -depth, 1e-9) << i;
  }
  EXPECT_GT(intersecting, 100);
}

TEST(Penetration, CapsuleCapsule) {
  const ConvexPart a = MakeCapsule(0.01, 0.1, Isometry3d::Identity());
  const ConvexPart b = MakeCapsule(0.015, 0.1, Isometry3d::Identity());
  // a along x from the origin; b along y through (0.05, -0.05, h): axes cross h apart.
  const Eigen::Quaterniond to_y(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()));
  for (double h : {0.02, 0.005}) {
    const PartDistance d =
        Distance(a, Pose(Vector3d::Zero()), b, Pose(Vector3d(0.05, -0.05, h), to_y));
    EXPECT_NEAR(d.distance_m, h - 0.025, 1e-9);
    EXPECT_NEAR((d.point_a - Vector3d(0.05, 0, 0.01)).norm(), 0.0, 1e-6);
  }
  // Parallel, side by side 12 mm apart: depth 25 - 12 mm.
  const PartDistance side = Distance(a, Pose(Vector3d::Zero()), b, Pose(Vector3d(0.03, 0.012, 0)));
  EXPECT_NEAR(side.distance_m, -0.013, 1e-9);
  // Crossing axes (cores intersect): depth is both radii, across both axes.
  const PartDistance cross =
      Distance(a, Pose(Vector3d::Zero()), b, Pose(Vector3d(0.05, -0.05, 0), to_y));
  EXPECT_NEAR(cross.distance_m, -0.025, 1e-12);
}

TEST(Penetration, CylinderOnABoxFace) {
  const ConvexPart box = MakeBox(Vector3d(0.3, 0.3, 0.1), Isometry3d::Identity());
  const ConvexPart cyl = MakeCylinder(0.03, 0.1, Isometry3d::Identity());
  // Standing on the top face (z = 0.05) with its lowest rim point 2 mm below it, upright and
  // tilted 1 mrad about x (the box face stays the minimum overlap direction).
  for (double tilt : {0.0, 1e-3}) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(tilt, Vector3d::UnitX()));
    const double centre_z = 0.05 + 0.05 * std::cos(tilt) + 0.03 * std::sin(tilt) - 0.002;
    const PartDistance d =
        Distance(box, Pose(Vector3d::Zero()), cyl, Pose(Vector3d(0.01, 0.02, centre_z), q));
    EXPECT_NEAR(d.distance_m, -0.002, 1e-9) << tilt;
    EXPECT_NEAR(d.point_a.z(), 0.05, 1e-9);
    ExpectWitnessConsistent(d);
  }
  // Touching exactly (the reported EPA abort is in such coplanar contacts): no abort.
  const PartDistance touch = Distance(box, Pose(Vector3d::Zero()), cyl, Pose(Vector3d(0, 0, 0.1)));
  EXPECT_NEAR(touch.distance_m, 0.0, 1e-9);
}

TEST(Penetration, SeparatedPairsAreFclGjkDistances) {
  // The same pairs through fcl::distance (signed-distance request, as Distance() did before):
  // separated parts never reach EPA there, and our GJK call must give identical numbers.
  Rng rng(11);
  const fcl::Boxd fbox(0.1, 0.05, 0.08);
  const fcl::Cylinderd fcyl(0.03, 0.12);
  const ConvexPart box = MakeBox(Vector3d(0.1, 0.05, 0.08), Isometry3d::Identity());
  const ConvexPart cyl = MakeCylinder(0.03, 0.12, Isometry3d::Identity());
  int separated = 0;
  for (int i = 0; i < 50; ++i) {
    const Isometry3d wa = Pose(Vector3d::Zero(), RandomRotation(rng));
    const Vector3d tb = rng.UniformVector3(-0.3, 0.3);
    const Isometry3d wb = Pose(tb, RandomRotation(rng));
    if (BoundingDistance(box, wa, cyl, wb) < 0.01) continue;
    ++separated;
    fcl::DistanceRequestd request;
    request.enable_nearest_points = true;
    request.enable_signed_distance = true;
    request.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::DistanceResultd result;
    fcl::distance(&fbox, fcl::Transform3d(wa.matrix()), &fcyl, fcl::Transform3d(wb.matrix()),
                  request, result);
    const PartDistance d = Distance(box, wa, cyl, wb);
    EXPECT_EQ(d.distance_m, result.min_distance);
    EXPECT_EQ(d.point_a, result.nearest_points[0]);
    EXPECT_EQ(d.point_b, result.nearest_points[1]);
  }
  EXPECT_GT(separated, 20);
}

TEST(Penetration, NearlyTouchingPairsNeverAbort) {
  // Boxes and cylinders resting on each other within 1e-9 m, in random yaw: the nearly
  // degenerate contacts where libccd's EPA asserted. The depth is at most the 1e-9 m sink.
  Rng rng(3);
  const ConvexPart slab = MakeBox(Vector3d(0.4, 0.4, 0.02), Isometry3d::Identity());
  const ConvexPart box = MakeBox(Vector3d(0.05, 0.05, 0.05), Isometry3d::Identity());
  const ConvexPart cyl = MakeCylinder(0.02, 0.08, Isometry3d::Identity());
  for (int i = 0; i < 100; ++i) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(rng.Uniform(-M_PI, M_PI), Vector3d::UnitZ()));
    const double box_sink = rng.Uniform(-1e-9, 1e-9), cyl_sink = rng.Uniform(-1e-9, 1e-9);
    const PartDistance db =
        Distance(slab, Pose(Vector3d::Zero()), box, Pose(Vector3d(0.01, 0, 0.035 + box_sink), q));
    const PartDistance dc =
        Distance(slab, Pose(Vector3d::Zero()), cyl, Pose(Vector3d(0, 0.02, 0.05 + cyl_sink), q));
    EXPECT_LE(std::abs(db.distance_m), 2e-6);
    EXPECT_LE(std::abs(dc.distance_m), 2e-6);
  }
}

}  // namespace
}  // namespace pbdvr::scene
