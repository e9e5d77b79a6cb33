// libpbdvr_fcl.so (pbdvr/scene/fcl_plugin_api.h): FCL's libccd GJK for geometry.cc's Distance.

#include <memory>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/convexity_based_algorithm/gjk_libccd.h>
#include <Eigen/Geometry>

#include "pbdvr/core/plugin.h"
#include "pbdvr/scene/fcl_plugin_api.h"

namespace pbdvr::scene {
namespace {

// A libccd object (FCL's shape with its world pose) and its support function.
class GjkObject {
 public:
  template <typename Shape>
  GjkObject(const Shape& shape, const fcl::Transform3d& world_from_shape)
      : object_(
            fcl::detail::GJKInitializer<double, Shape>::createGJKObject(shape, world_from_shape)),
        support_(fcl::detail::GJKInitializer<double, Shape>::getSupportFunction()),
        destroy_(&fcl::detail::GJKInitializer<double, Shape>::deleteGJKObject) {}
  GjkObject(const GjkObject&) = delete;
  GjkObject& operator=(const GjkObject&) = delete;
  ~GjkObject() { destroy_(object_); }
  void* object() const { return object_; }
  fcl::detail::GJKSupportFunction support() const { return support_; }

 private:
  void* object_;
  fcl::detail::GJKSupportFunction support_;
  void (*destroy_)(void*);
};

// Kinds as ConvexPart::Kind.
std::unique_ptr<GjkObject> MakeGjkObject(const GjkShape& s) {
  fcl::Transform3d tf;
  tf.matrix() = Eigen::Map<const Eigen::Matrix4d>(s.world_from_shape);
  const double* size = s.size_m;
  switch (s.kind) {
    case 0:
      return std::make_unique<GjkObject>(fcl::Boxd(size[0], size[1], size[2]), tf);
    case 1:
      return std::make_unique<GjkObject>(fcl::Cylinderd(size[0], size[2]), tf);
    case 2:
      return std::make_unique<GjkObject>(fcl::Sphered(size[0]), tf);
    case 3:
      return std::make_unique<GjkObject>(fcl::Capsuled(size[0], size[2]), tf);
  }
  return nullptr;
}

bool GjkDistance(const GjkShape& a, const GjkShape& b, unsigned iterations, double tolerance,
                 double* distance_m, double point_a[3], double point_b[3]) {
  const auto ga = MakeGjkObject(a), gb = MakeGjkObject(b);
  if (!ga || !gb) return false;
  double d = 0.0;
  Eigen::Vector3d pa, pb;
  if (!fcl::detail::GJKDistance(ga->object(), ga->support(), gb->object(), gb->support(),
                                iterations, tolerance, &d, &pa, &pb)) {
    return false;
  }
  *distance_m = d;
  for (int i = 0; i < 3; ++i) {
    point_a[i] = pa[i];
    point_b[i] = pb[i];
  }
  return true;
}

const FclApi kApi{&GjkDistance};

}  // namespace
}  // namespace pbdvr::scene

PBDVR_PLUGIN_ENTRY(fcl, pbdvr::scene::FclApi, pbdvr::scene::kApi)
