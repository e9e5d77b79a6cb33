#include "pbdvr/scene/geometry.h"

#include <gtest/gtest.h>

#include "pbdvr/scene/contacts.h"
#include "testing/scenes.h"

namespace pbdvr::scene {
namespace {

using Eigen::Vector3d;
using testing::At;

TEST(Geometry, SphereAboveABoxFace) {
  // A 10 cm cube at the origin and a sphere of radius 2 cm centred above its top face.
  const ConvexPart box = MakeBox(Vector3d(0.1, 0.1, 0.1), Eigen::Isometry3d::Identity());
  const ConvexPart ball = MakeSphere(0.02, Eigen::Isometry3d::Identity());
  for (double gap : {0.03, 0.005, 0.001}) {
    const PartDistance d = Distance(box, At(0, 0, 0), ball, At(0.01, -0.02, 0.05 + 0.02 + gap));
    EXPECT_NEAR(d.distance_m, gap, 1e-6);
    // libccd's GJK stops within about 0.05 mm of the exact witness points.
    EXPECT_NEAR((d.point_a - Vector3d(0.01, -0.02, 0.05)).norm(), 0.0, 1e-4);
    EXPECT_NEAR((d.point_b - Vector3d(0.01, -0.02, 0.05 + gap)).norm(), 0.0, 1e-4);
    EXPECT_TRUE(SurfaceNormal(box, d.point_a).isApprox(Vector3d::UnitZ()));
  }
}

TEST(Geometry, SpherePenetratingABoxFace) {
  const ConvexPart box = MakeBox(Vector3d(0.1, 0.1, 0.1), Eigen::Isometry3d::Identity());
  const ConvexPart ball = MakeSphere(0.02, Eigen::Isometry3d::Identity());
  // Pushed 3 mm into the +x face: signed distance -3 mm.
  const PartDistance d = Distance(box, At(0, 0, 0), ball, At(0.05 + 0.02 - 0.003, 0.01, 0.0));
  EXPECT_NEAR(d.distance_m, -0.003, 1e-4);
  EXPECT_TRUE(SurfaceNormal(box, Vector3d(0.049, 0.01, 0)).isApprox(Vector3d::UnitX()));
}

TEST(Geometry, RotatedBoxAndCapsule) {
  // A box turned 90 degrees about z: its 0.2 m x extent now lies along world y.
  const ConvexPart box = MakeBox(Vector3d(0.2, 0.04, 0.04), Eigen::Isometry3d::Identity());
  const ConvexPart cap = MakeCapsule(0.01, 0.05, Eigen::Isometry3d::Identity());
  // Capsule along world x starting 3 cm beyond the box's +x face (at 0.02): distance 2 cm.
  const PartDistance d = Distance(box, At(0, 0, 0, M_PI / 2), cap, At(0.05, 0.0, 0.0));
  EXPECT_NEAR(d.distance_m, 0.05 - 0.02 - 0.01, 1e-6);
}

TEST(Geometry, NormalsOfCylinderAndSphere) {
  const ConvexPart cyl = MakeCylinder(0.02, 0.1, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(SurfaceNormal(cyl, Vector3d(0, 0.02, 0.01)).isApprox(Vector3d::UnitY()));
  EXPECT_TRUE(SurfaceNormal(cyl, Vector3d(0.005, 0, -0.05)).isApprox(-Vector3d::UnitZ()));
  const ConvexPart s = MakeSphere(0.03, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(SurfaceNormal(s, Vector3d(0.03, 0.03, 0)).isApprox(Vector3d(1, 1, 0).normalized()));
}

TEST(Geometry, ContainerHoleIsOpen) {
  SceneObject c;
  c.name = "c";
  c.role = Role::kContainer;
  c.shape = Shape::kContainer;
  c.size_m = {0.1, 0.1, 0.06};
  c.hole_radius_m = 0.015;
  c.hole_depth_m = 0.04;
  const auto parts = ConvexParts(c);
  ASSERT_EQ(parts.size(), 5u);
  // A 1 cm peg inside the hole, bottom 1 cm above the hole's floor, touches no part.
  const ConvexPart peg = MakeCylinder(0.01, 0.04, Eigen::Isometry3d::Identity());
  const double floor_z = -0.03 + 0.02;
  double nearest = 1.0;
  for (const auto& p : parts) {
    nearest = std::min(nearest,
                       Distance(p, p.object_from_part, peg, At(0, 0, floor_z + 0.03)).distance_m);
  }
  EXPECT_NEAR(nearest, 0.005, 1e-5);  // the walls of the square hole, 1.5 cm from the axis
}

TEST(Geometry, BoundingDistanceIsALowerBound) {
  const ConvexPart box = MakeBox(Vector3d(0.1, 0.05, 0.02), Eigen::Isometry3d::Identity());
  const ConvexPart cap = MakeCapsule(0.01, 0.04, Eigen::Isometry3d::Identity());
  for (int i = 0; i < 20; ++i) {
    const auto pa = At(0.01 * i, 0.0, 0.0, 0.1 * i), pb = At(0.12, 0.005 * i, 0.01, -0.2 * i);
    EXPECT_LE(BoundingDistance(box, pa, cap, pb), Distance(box, pa, cap, pb).distance_m + 1e-12);
  }
}

}  // namespace
}  // namespace pbdvr::scene
