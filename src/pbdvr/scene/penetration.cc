#include "pbdvr/scene/penetration.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace pbdvr::scene {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Kind = ConvexPart::Kind;

// Below this a direction component counts as zero (its support is a face or an edge).
constexpr double kFlat = 1e-12;

// Sphere and capsule are a core (centre point, axis segment) grown by a radius.
double Radius(const ConvexPart& p) {
  return p.kind == Kind::kSphere || p.kind == Kind::kCapsule ? p.size_m.x() : 0.0;
}

// Support value of the part's core in unit direction d_local (part frame, no translation).
double CoreSupport(const ConvexPart& p, const Vector3d& d) {
  switch (p.kind) {
    case Kind::kBox:
      return 0.5 * d.cwiseAbs().dot(p.size_m);
    case Kind::kCylinder:
      return p.size_m.x() * std::hypot(d.x(), d.y()) + 0.5 * p.size_m.z() * std::abs(d.z());
    case Kind::kSphere:
      return 0.0;
    case Kind::kCapsule:
      return std::max(0.0, p.size_m.z() * d.x());
  }
  return 0.0;
}

// World support value h(d) of the whole part for a unit world direction d.
double Support(const ConvexPart& p, const Isometry3d& w, const Vector3d& d) {
  return CoreSupport(p, w.linear().transpose() * d) + Radius(p) + w.translation().dot(d);
}

// A point of the part's core where its support in d_local is attained; where the support is a
// face or an edge (a zero component), the point of it nearest to `hint` (part frame).
Vector3d CoreSupportPoint(const ConvexPart& p, const Vector3d& d, const Vector3d& hint) {
  switch (p.kind) {
    case Kind::kBox: {
      Vector3d s;
      for (int i = 0; i < 3; ++i) {
        const double h = 0.5 * p.size_m(i);
        s(i) = std::abs(d(i)) > kFlat ? std::copysign(h, d(i)) : std::clamp(hint(i), -h, h);
      }
      return s;
    }
    case Kind::kCylinder: {
      const double r = p.size_m.x(), hh = 0.5 * p.size_m.z();
      const double z =
          std::abs(d.z()) > kFlat ? std::copysign(hh, d.z()) : std::clamp(hint.z(), -hh, hh);
      const double rho = std::hypot(d.x(), d.y());
      Eigen::Vector2d xy = hint.head<2>();
      if (rho > kFlat) {
        xy = r * d.head<2>() / rho;
      } else if (xy.norm() > r) {
        xy *= r / xy.norm();
      }
      return Vector3d(xy.x(), xy.y(), z);
    }
    case Kind::kSphere:
      return Vector3d::Zero();
    case Kind::kCapsule: {
      const double len = p.size_m.z();
      const double x =
          std::abs(d.x()) > kFlat ? (d.x() > 0 ? len : 0.0) : std::clamp(hint.x(), 0.0, len);
      return Vector3d(x, 0, 0);
    }
  }
  return Vector3d::Zero();
}

// World support point of the whole part in unit world direction d, near `hint` (world).
Vector3d SupportPoint(const ConvexPart& p, const Isometry3d& w, const Vector3d& d,
                      const Vector3d& hint) {
  const Vector3d core = CoreSupportPoint(p, w.linear().transpose() * d, w.inverse() * hint);
  return w * core + Radius(p) * d;
}

// The nearest point of the part's core to q (world).
Vector3d NearestOnCore(const ConvexPart& p, const Isometry3d& w, const Vector3d& q) {
  Vector3d l = w.inverse() * q;
  switch (p.kind) {
    case Kind::kBox:
      l = l.cwiseMax(-0.5 * p.size_m).cwiseMin(0.5 * p.size_m);
      break;
    case Kind::kCylinder: {
      const double r = p.size_m.x(), hh = 0.5 * p.size_m.z(), rho = std::hypot(l.x(), l.y());
      if (rho > r) l.head<2>() *= r / rho;
      l.z() = std::clamp(l.z(), -hh, hh);
      break;
    }
    case Kind::kSphere:
      l.setZero();
      break;
    case Kind::kCapsule:
      l = Vector3d(std::clamp(l.x(), 0.0, p.size_m.z()), 0, 0);
      break;
  }
  return w * l;
}

struct CorePair {
  double distance_m = 0.0;
  Vector3d on_a, on_b;
};

// Distance between the cores when a's core is a point or a segment: the distance from a's
// axis point at t to b's core is convex in t, so a golden-section search finds its minimum.
CorePair CoreDistance(const ConvexPart& a, const Isometry3d& wa, const ConvexPart& b,
                      const Isometry3d& wb) {
  const double len = a.kind == Kind::kCapsule ? a.size_m.z() : 0.0;
  auto at = [&](double t) {
    CorePair c;
    c.on_a = wa * Vector3d(t, 0, 0);
    c.on_b = NearestOnCore(b, wb, c.on_a);
    c.distance_m = (c.on_a - c.on_b).norm();
    return c;
  };
  if (len <= 0.0) return at(0.0);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0.0, hi = len, x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = at(x1).distance_m, f2 = at(x2).distance_m;
  while (hi - lo > 1e-12 * std::max(1.0, len)) {
    if (f1 <= f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = at(x1).distance_m;
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = at(x2).distance_m;
    }
  }
  CorePair best = at(0.5 * (lo + hi));
  for (double t : {0.0, len}) {
    const CorePair end = at(t);
    if (end.distance_m < best.distance_m) best = end;
  }
  return best;
}

// World directions that are edges (box axes, cylinder and capsule axes) and face normals.
std::vector<Vector3d> Axes(const ConvexPart& p, const Isometry3d& w) {
  const auto& r = w.linear();
  switch (p.kind) {
    case Kind::kBox:
      return {r.col(0), r.col(1), r.col(2)};
    case Kind::kCylinder:
      return {r.col(2)};
    case Kind::kSphere:
      return {};
    case Kind::kCapsule:
      return {r.col(0), r.col(0).unitOrthogonal()};
  }
  return {};
}

std::vector<Vector3d> CandidateDirections(const ConvexPart& a, const Isometry3d& wa,
                                          const ConvexPart& b, const Isometry3d& wb) {
  const std::vector<Vector3d> ea = Axes(a, wa), eb = Axes(b, wb);
  std::vector<Vector3d> out(ea);
  out.insert(out.end(), eb.begin(), eb.end());
  // Edge-edge normals complete the separating-axis set of two polytopes (SAT).
  for (const Vector3d& u : ea) {
    for (const Vector3d& v : eb) {
      const Vector3d n = u.cross(v);
      if (n.norm() > 1e-9) out.push_back(n.normalized());
    }
  }
  const Vector3d centres = wb * b.centre_m - wa * a.centre_m;
  if (centres.norm() > 1e-12) out.push_back(centres.normalized());
  // A cylinder's side normal towards the other part's centre.
  auto radial = [&](const ConvexPart& p, const Isometry3d& w, const Vector3d& to) {
    if (p.kind != Kind::kCylinder) return;
    const Vector3d z = w.linear().col(2), v = to - w.translation();
    const Vector3d side = v - v.dot(z) * z;
    if (side.norm() > 1e-12) out.push_back(side.normalized());
  };
  radial(a, wa, wb * b.centre_m);
  radial(b, wb, wa * a.centre_m);
  return out;
}

// A fixed, nearly uniform grid of directions on the unit sphere (Fibonacci lattice).
const std::vector<Vector3d>& SphereGrid() {
  static const std::vector<Vector3d> grid = [] {
    constexpr int kCount = 256;
    std::vector<Vector3d> g;
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < kCount; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / kCount, rho = std::sqrt(1.0 - z * z);
      g.emplace_back(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
    }
    return g;
  }();
  return grid;
}

// Pattern search on the sphere: steps along the tangent plane, halved when none improves.
Vector3d Refine(const std::function<double(const Vector3d&)>& overlap, Vector3d d) {
  double best = overlap(d);
  for (double step = 0.05; step > 1e-10;) {
    const Vector3d u = d.unitOrthogonal(), v = d.cross(u);
    bool moved = false;
    for (const Vector3d& t : {u, Vector3d(-u), v, Vector3d(-v), Vector3d(u + v), Vector3d(u - v),
                              Vector3d(-u + v), Vector3d(-u - v)}) {
      const Vector3d e = (d + step * t).normalized();
      const double f = overlap(e);
      if (f < best) best = f, d = e, moved = true;
    }
    if (!moved) step *= 0.5;
  }
  return d;
}

Vector3d MinimumOverlapDirection(const ConvexPart& a, const Isometry3d& wa, const ConvexPart& b,
                                 const Isometry3d& wb) {
  const std::function<double(const Vector3d&)> overlap = [&](const Vector3d& d) {
    return Support(a, wa, d) + Support(b, wb, -d);
  };
  std::vector<Vector3d> starts;
  for (const Vector3d& c : CandidateDirections(a, wa, b, wb)) {
    starts.push_back(c);
    starts.push_back(-c);
  }
  // Boxes, points and segments are polytopes: the minimum lies on a candidate axis (SAT).
  const bool polytopes = a.kind != Kind::kCylinder && b.kind != Kind::kCylinder;
  auto best_of = [&](const std::vector<Vector3d>& ds) {
    return *std::min_element(ds.begin(), ds.end(), [&](const Vector3d& x, const Vector3d& y) {
      return overlap(x) < overlap(y);
    });
  };
  const Vector3d best = best_of(starts);
  if (polytopes) return best;
  // A cylinder's rim makes the minimum smooth: refine from the best candidate and grid point.
  const Vector3d from_candidate = Refine(overlap, best);
  const Vector3d from_grid = Refine(overlap, best_of(SphereGrid()));
  return overlap(from_candidate) <= overlap(from_grid) ? from_candidate : from_grid;
}

PartDistance FromDirection(const ConvexPart& a, const Isometry3d& wa, const ConvexPart& b,
                           const Isometry3d& wb, const Vector3d& d) {
  PartDistance out;
  out.distance_m = -(Support(a, wa, d) + Support(b, wb, -d));
  // Where a support is a face or an edge, take its point nearest to the other's support.
  const Vector3d pb0 = SupportPoint(b, wb, -d, wa * a.centre_m);
  out.point_a = SupportPoint(a, wa, d, pb0);
  out.point_b = SupportPoint(b, wb, -d, out.point_a);
  return out;
}

PartDistance Swapped(PartDistance d) {
  std::swap(d.point_a, d.point_b);
  return d;
}

}  // namespace

PartDistance PenetrationDistance(const ConvexPart& a, const Isometry3d& wa, const ConvexPart& b,
                                 const Isometry3d& wb) {
  // With a sphere or capsule whose core lies outside the other part's core, the depth is the
  // radii minus the core distance, along the line of the nearest core points (exact).
  const bool a_thin = Radius(a) > 0, b_thin = Radius(b) > 0;
  if (a_thin || b_thin) {
    const bool swap = !a_thin;
    const ConvexPart& p = swap ? b : a;
    const ConvexPart& q = swap ? a : b;
    const Isometry3d& wp = swap ? wb : wa;
    const Isometry3d& wq = swap ? wa : wb;
    const CorePair c = CoreDistance(p, wp, q, wq);
    if (c.distance_m > 1e-9) {
      const Vector3d n = (c.on_b - c.on_a) / c.distance_m;  // from p's core to q's core
      PartDistance d;
      d.distance_m = c.distance_m - Radius(p) - Radius(q);
      d.point_a = c.on_a + Radius(p) * n;
      d.point_b = c.on_b - Radius(q) * n;
      return swap ? Swapped(d) : d;
    }
  }
  return FromDirection(a, wa, b, wb, MinimumOverlapDirection(a, wa, b, wb));
}

}  // namespace pbdvr::scene
