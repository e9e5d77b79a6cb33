#include "pbdvr/nurbs/demo_points.h"

#include <algorithm>
#include <numeric>

#include "pbdvr/core/error.h"

namespace pbdvr::nurbs {

OrderedPoints OrderDemonstrationPoints(const std::vector<Points>& demos, PointOrder order) {
  if (ToString(order).empty()) {
    Fail("unknown point order {} (distance or arclength)", static_cast<int>(order));
  }
  if (demos.empty()) Fail("no demonstration to fit");
  size_t total = 0;
  for (size_t d = 0; d < demos.size(); ++d) {
    if (demos[d].empty()) Fail("demonstration {} has no points", d);
    for (size_t k = 0; k < demos[d].size(); ++k) {
      if (!demos[d][k].allFinite()) Fail("demonstration {} point {} is not finite", d, k);
    }
    total += demos[d].size();
  }
  if (total < 2) Fail("at least 2 points are needed to fit a curve (got {})", total);
  const bool single = demos.size() == 1;
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), end = Eigen::Vector3d::Zero();
  for (const auto& d : demos) start += d.front(), end += d.back();
  start /= static_cast<double>(demos.size());
  end /= static_cast<double>(demos.size());

  struct Item {
    Eigen::Vector3d q;
    double key;
  };
  std::vector<Item> items;
  items.reserve(total);
  if (order == PointOrder::kDistance) {
    for (const auto& d : demos) {
      for (const auto& q : d) items.push_back({q, (q - start).norm()});
    }
  } else {
    for (size_t di = 0; di < demos.size(); ++di) {
      const Points& d = demos[di];
      std::vector<double> s(d.size(), 0.0);
      for (size_t k = 1; k < d.size(); ++k) s[k] = s[k - 1] + (d[k] - d[k - 1]).norm();
      if (d.size() > 1 && !(s.back() > 0.0)) {
        Fail("demonstration {} has zero length (all its points coincide)", di);
      }
      for (size_t k = 0; k < d.size(); ++k) {
        items.push_back({d[k], d.size() > 1 ? s[k] / s.back() : 0.5});
      }
    }
  }
  // Stable: ties keep demonstration order, so the result does not depend on the sort routine.
  std::stable_sort(items.begin(), items.end(),
                   [](const Item& a, const Item& b) { return a.key < b.key; });
  OrderedPoints out;
  if (!single) out.points.push_back(start);
  for (const auto& it : items) out.points.push_back(it.q);
  if (!single) out.points.push_back(end);
  if (order == PointOrder::kArcLength) {
    if (!single) out.params.push_back(0.0);
    for (const auto& it : items) out.params.push_back(it.key);
    if (!single) out.params.push_back(1.0);
  } else if (single && (out.points.front() - start).norm() > 0.0) {
    Fail("internal: the first sorted point is not the start point");
  }
  return out;
}

}  // namespace pbdvr::nurbs
