// Greedy knot removal within an error bound (P&T 9.4.4 with A5.8; the queue of A9.1).
//
// The greedy rule: remove the knot with the smallest removal bound B among those whose removal
// keeps every point's accumulated bound within E; after a removal try again. Rescanning every
// bound after each removal made this O(n^2) bounds (each copying the curve) for n knots. Here
// the curve is a linked list of knot slots, so a removal edits O(p) slots, and the bounds sit in
// a priority queue: a removal changes the bounds of the knots within p + 1 slots of it only, and
// the error test of a knot that failed it before can change only when the removal is within a
// few supports of it. Everything else keeps its queue entry, or stays blocked, exactly as in
// the rescan, which therefore removes the same knots in the same order with the same
// arithmetic: the result is bit-identical to it (tests/nurbs/knot_removal_test.cc checks).

#include "pbdvr/nurbs/knot_removal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

#include "pbdvr/core/error.h"
#include "pbdvr/nurbs/basis.h"
#include "pbdvr/nurbs/slot_curve.h"

namespace pbdvr::nurbs::internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The span of u in window w: the one FindSpan gives on the whole curve (the window reaches the
// ends of the domain whenever u can be at them).
int LocalSpan(const Window& w, double u, double u_max) {
  if (u >= u_max) {
    for (int j = static_cast<int>(w.knots.size()) - 2; j > 0; --j) {
      if (w.knots[j] < w.knots[j + 1]) return j;
    }
    return 0;
  }
  return static_cast<int>(std::upper_bound(w.knots.begin(), w.knots.end(), u) - w.knots.begin()) -
         1;
}

// The change of the curve at u caused by removing the window's knot (multiplicity s) once, per
// unit of its bound B (P&T 9.4.4): N_{i,p}(u) with i = r - (p+s)/2 when p + s is even; when odd
// the two control points i-1 and i next to the mismatch share it (a conservative sum). Called
// for increasing u, so the span is found by walking on.
class RemovalWeights {
 public:
  RemovalWeights(const Window& w, int p, int s, double u_max)
      : w_(w), p_(p), s_(s), u_max_(u_max), n_(p + 1), scratch_(2 * (p + 1)) {}

  double operator()(double u) {
    const int count = static_cast<int>(w_.knots.size());
    if (u >= u_max_ || span_ < 0) {
      span_ = LocalSpan(w_, u, u_max_);
    } else {
      while (span_ + 1 < count && w_.knots[span_ + 1] <= u) ++span_;
    }
    BasisFunctionsInto(span_, u, p_, w_.knots.data(), n_.data(), scratch_.data());
    if ((p_ + s_) % 2 == 0) return Basis(w_.r - (p_ + s_) / 2);
    const int i = w_.r - p_ + (p_ - s_ + 1) / 2;
    return std::min(1.0, Basis(i - 1) + Basis(i));
  }

 private:
  double Basis(int index) const {
    return index < span_ - p_ || index > span_ ? 0.0 : n_[index - (span_ - p_)];
  }
  const Window& w_;
  int p_, s_;
  double u_max_;
  int span_ = -1;
  std::vector<double> n_, scratch_;
};

// Windows: a knot's bound reads p + 1 slots before it and p + 2 after (A5.8); its error test
// reads the spans of the points within [u_{r-p-1}, u_{r+p+1}] and their basis functions, at most
// 3p + 4 slots away. A removal changes the bounds of the knots within p + 2 slots of it and the
// error tests of those within 4p + 8 (errors, points and knots all within those distances).
int BoundBack(int p) { return p + 1; }
int BoundAhead(int p) { return p + 2; }
int TestBack(int p) { return 3 * p + 3; }
int TestAhead(int p) { return 3 * p + 4; }
int BoundReach(int p) { return p + 2; }
int TestReach(int p) { return 4 * p + 8; }

}  // namespace

Curve RemoveKnotsWithinBound(const Curve& curve, const std::vector<double>& params,
                             std::vector<double>& errors, double tolerance) {
  const int p = curve.degree();
  const bool rational = curve.is_rational();
  SlotCurve list(p, curve.knots(), ToHomogeneous(curve));
  const double u_max = list.u_max();
  using Entry = std::tuple<double, double, int, int>;  // bound, knot, slot, stamp
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  Window around;  // reused: no allocation per bound
  const auto bound_of = [&](int id) {
    list.CutInto(id, BoundBack(p), BoundAhead(p), &around);
    return RemovalBoundH(p, around.knots, around.pw, list.slot(id).knot);
  };
  // (Re)queues a knot unless its valid entry already has this bound: far fewer stale entries.
  const auto enqueue = [&](int id) {
    Slot& slot = list.slot(id);
    const double bound = bound_of(id);
    if (slot.queued && bound == slot.bound) return;
    slot.blocked = false;
    ++slot.stamp;
    // Knots whose bound is infinite or NaN are never chosen (as by the rescan's "b < best").
    slot.queued = std::isfinite(bound);
    slot.bound = bound;
    if (slot.queued) queue.emplace(bound, slot.knot, id, slot.stamp);
  };
  {
    std::vector<Entry> initial;
    for (int id = list.head(); id >= 0; id = list.slot(id).next) {
      if (!list.IsKnotEnd(id)) continue;
      Slot& slot = list.slot(id);
      slot.bound = bound_of(id);
      slot.queued = std::isfinite(slot.bound);
      if (slot.queued) initial.emplace_back(slot.bound, slot.knot, id, slot.stamp);
    }
    queue = decltype(queue)(std::greater<>(), std::move(initial));  // heapify: O(n)
  }
  std::vector<double> updated;
  Window w;
  while (!queue.empty()) {
    const auto [bound, u, id, stamp] = queue.top();
    queue.pop();
    Slot& slot = list.slot(id);
    if (!slot.alive || slot.stamp != stamp) continue;
    slot.queued = false;
    list.CutInto(id, TestBack(p), TestAhead(p), &w);
    const int r = w.r, s = Multiplicity(w.knots, u);
    // Points whose error can change lie in the support [u_{r-p-1}, u_{r+p+1}].
    const double lo = w.knots[r - p - 1], hi = w.knots[r + p + 1];
    const size_t k0 = std::lower_bound(params.begin(), params.end(), lo) - params.begin();
    const size_t k1 = std::upper_bound(params.begin(), params.end(), hi) - params.begin();
    updated.clear();
    bool ok = true;
    RemovalWeights weight(w, p, s, u_max);
    for (size_t k = k0; k < k1 && ok; ++k) {
      const double e = errors[k] + bound * weight(params[k]);
      ok = e <= tolerance;
      updated.push_back(e);
    }
    if (!ok || RemoveKnotH(p, w.knots, w.pw, u, 1, kInfinity) != 1) {
      slot.blocked = true;  // until a removal nearby changes its bound or its points' errors
      continue;
    }
    std::copy(updated.begin(), updated.end(), errors.begin() + k0);
    const int before = w.ids[r - 1];  // the slot in front of the removed one survives
    list.CommitRemoval(w, rational);
    // Re-queue the knots whose bound may have changed, and the blocked ones whose test may have.
    int first = before, distance = 0;
    while (distance < TestReach(p) && list.slot(first).prev >= 0) {
      first = list.slot(first).prev, ++distance;
    }
    for (int cur = first, offset = -distance; cur >= 0 && offset <= TestReach(p) + 1;
         cur = list.slot(cur).next, ++offset) {
      if (!list.IsKnotEnd(cur)) continue;
      const bool near = offset >= -BoundReach(p) && offset <= BoundReach(p) + 1;
      if (near || list.slot(cur).blocked) enqueue(cur);
    }
  }
  std::vector<double> knots;
  HPoints pw;
  list.Export(&knots, &pw);
  return FromHomogeneous(p, std::move(knots), pw, rational);
}

}  // namespace pbdvr::nurbs::internal
