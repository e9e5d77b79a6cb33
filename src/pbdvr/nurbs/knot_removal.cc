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
// arithmetic: the result is bit-identical to it (tests/nurbs/errbound_test.cc checks).

#include "pbdvr/nurbs/knot_removal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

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

// The knots' bounds, smallest first, ties to the smaller slot id (here the smaller knot, the
// rescan's order): an indexed 4-ary heap, one entry per knot whose key is changed in place, so
// no stale entries pile up, and a node's children share a cache line or two.
class BoundQueue {
 public:
  explicit BoundQueue(int slots) : pos_(slots, -1) {}
  bool empty() const { return heap_.empty(); }
  // The id of the smallest entry (-1 when empty): usually the next one popped.
  int TopId() const { return heap_.empty() ? -1 : heap_.front().id; }
  // Unordered until Heapify.
  void Append(int id, double bound) {
    pos_[id] = static_cast<int>(heap_.size());
    heap_.push_back({bound, id});
  }
  // Sifts down every node that has a child, the last one being the parent of the last node. A
  // curve without interior knots (a straight segment once its first pass removed them all)
  // leaves the heap empty, and then there is no node 0 to sift.
  void Heapify() {
    const int count = static_cast<int>(heap_.size());
    if (count < 2) return;
    for (int i = (count - 2) / 4; i >= 0; --i) Down(i);
  }
  void Set(int id, double bound) {
    if (pos_[id] < 0) {
      Append(id, bound);
      Up(pos_[id]);
      return;
    }
    const int i = pos_[id];
    const bool smaller = Less({bound, id}, heap_[i]);
    heap_[i].bound = bound;
    if (smaller) {
      Up(i);
    } else {
      Down(i);
    }
  }
  void Erase(int id) {
    const int i = pos_[id];
    if (i < 0) return;
    Remove(i);
  }
  std::pair<double, int> PopMin() {
    const Node top = heap_.front();
    Remove(0);
    return {top.bound, top.id};
  }

 private:
  struct Node {
    double bound;
    int id;
  };
  static bool Less(const Node& a, const Node& b) {
    return a.bound < b.bound || (a.bound == b.bound && a.id < b.id);
  }
  void Place(int i, const Node& node) {
    heap_[i] = node;
    pos_[node.id] = i;
  }
  void Remove(int i) {
    pos_[heap_[i].id] = -1;
    const Node last = heap_.back();
    heap_.pop_back();
    if (i == static_cast<int>(heap_.size())) return;
    Place(i, last);
    if (i > 0 && Less(last, heap_[(i - 1) / 4])) {
      Up(i);
    } else {
      Down(i);
    }
  }
  void Up(int i) {
    const Node node = heap_[i];
    while (i > 0) {
      const int parent = (i - 1) / 4;
      if (!Less(node, heap_[parent])) break;
      Place(i, heap_[parent]);
      i = parent;
    }
    Place(i, node);
  }
  void Down(int i) {
    const Node node = heap_[i];
    const int count = static_cast<int>(heap_.size());
    for (;;) {
      const int first = 4 * i + 1;
      if (first >= count) break;
      int best = first;
      for (int c = first + 1; c < std::min(first + 4, count); ++c) {
        if (Less(heap_[c], heap_[best])) best = c;
      }
      if (!Less(heap_[best], node)) break;
      Place(i, heap_[best]);
      i = best;
    }
    Place(i, node);
  }
  std::vector<Node> heap_;
  std::vector<int> pos_;  // index in heap_ of each slot's entry, -1 when it has none
};

// A hint to the cache (no effect on any value).
inline void Prefetch(const void* address) {
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(address);
#else
  (void)address;
#endif
}

// Whether the bound of the knot at `offset` (its place after the removal counted from the slot
// in front of the removed one) is the same as before: it is a function of its window alone,
// the knots of the slots from p + 1 before it to p + 2 after and the points of those up to 1
// after it, and that window held the removed slot (between places 0 and 1) when -(p + 1) <=
// offset <= p + 1; `changed` are the first and last places whose point changed. A knot still
// queued with an unchanged bound would be left as it is.
bool SameBound(int p, int offset, const std::pair<int, int>& changed) {
  if (offset >= -(p + 1) && offset <= p + 1) return false;
  return changed.first > changed.second || offset - (p + 1) > changed.second ||
         offset + 1 < changed.first;
}

}  // namespace

Curve RemoveKnotsWithinBound(const Curve& curve, const std::vector<double>& params,
                             std::vector<double>& errors, double tolerance) {
  const int p = curve.degree();
  const bool rational = curve.is_rational();
  SlotCurve list(p, curve.knots(), ToHomogeneous(curve));
  const double u_max = list.u_max();
  const int slots = static_cast<int>(curve.knots().size());
  // No slot is added here, so slot ids keep the order of the knots, and every slot keeps its
  // knot: the points at or after it, and after it, are found once by a merge (the binary
  // searches they replace missed the cache at every step on long inputs).
  std::vector<size_t> first_at(slots), first_after(slots);
  {
    size_t at = 0, after = 0;
    for (int id = 0; id < slots; ++id) {
      const double u = list.slot(id).knot;
      while (at < params.size() && params[at] < u) ++at;
      while (after < params.size() && !(u < params[after])) ++after;
      first_at[id] = at, first_after[id] = after;
    }
  }
  BoundQueue queue(slots);
  Window around;  // reused: no allocation per bound
  HPoints scratch;
  const auto bound_of = [&](int id) {
    list.CutInto(id, BoundBack(p), BoundAhead(p), &around);
    return RemovalBoundH(p, around.knots, around.pw, list.slot(id).knot, &scratch);
  };
  // (Re)queues a knot with its new bound; one entry per knot, so nothing goes stale.
  const auto enqueue = [&](int id) {
    Slot& slot = list.slot(id);
    const double bound = bound_of(id);
    if (slot.queued && bound == slot.bound) return;
    slot.blocked = false;
    // Knots whose bound is infinite or NaN are never chosen (as by the rescan's "b < best").
    slot.queued = std::isfinite(bound);
    slot.bound = bound;
    if (slot.queued) {
      queue.Set(id, bound);
    } else {
      queue.Erase(id);
    }
  };
  for (int id = list.head(); id >= 0; id = list.slot(id).next) {
    if (!list.IsKnotEnd(id)) continue;
    Slot& slot = list.slot(id);
    slot.bound = bound_of(id);
    slot.queued = std::isfinite(slot.bound);
    if (slot.queued) queue.Append(id, slot.bound);
  }
  queue.Heapify();
  // A blocked knot away from the removal (its bound unchanged) whose error test reads no knot and
  // no error the removal changed would fail that test again: it stays blocked rather than being
  // queued, popped and blocked again. `offset` is its place after the removal counted from the
  // slot in front of the removed one (0); the test reads its window's knots (TestBack(p) slots
  // before it, TestAhead(p) after) and the errors of its support's points; the removal changed
  // the errors [k0, k1). Whenever a later removal changes what it reads, that removal's walk
  // queues it with the bound it would have kept in the queue, so the pops are the same.
  const auto same_test = [&](int id, int offset, size_t k0, size_t k1) {
    // The removed slot sat between offsets 0 and 1: -offset + 1 slots after a knot at offset
    // <= 0, offset slots before one at offset >= 1.
    if (!(offset < 1 - TestAhead(p) || offset > TestBack(p))) return false;
    int lo = id, hi = id;
    for (int j = 0; j <= p; ++j) lo = list.slot(lo).prev, hi = list.slot(hi).next;
    return first_after[hi] <= k0 || first_at[lo] >= k1;
  };
  std::vector<double> updated;
  Window w;
  while (!queue.empty()) {
    const auto [bound, id] = queue.PopMin();
    // A pop lands anywhere in tens of megabytes of slots, indices and data: ask for the next
    // one's slot and indices now (a prefetch changes no result), and for the data around this
    // one's points, whose index the last round's prefetch brought in.
    if (const int next = queue.TopId(); next >= 0) {
      Prefetch(&list.slot(next));
      Prefetch(&first_at[std::max(0, next - p - 1)]);
      Prefetch(&first_after[std::min(slots - 1, next + p + 1)]);
    }
    {
      const size_t k = first_at[id];
      Prefetch(params.data() + k);
      Prefetch(errors.data() + k);
      if (k >= 8) Prefetch(params.data() + k - 8), Prefetch(errors.data() + k - 8);
    }
    Slot& slot = list.slot(id);
    const double u = slot.knot;
    slot.queued = false;
    list.CutInto(id, TestBack(p), TestAhead(p), &w);
    const int r = w.r, s = Multiplicity(w.knots, u);
    // Points whose error can change lie in the support [u_{r-p-1}, u_{r+p+1}].
    const size_t k0 = first_at[w.ids[r - p - 1]], k1 = first_after[w.ids[r + p + 1]];
    updated.clear();
    bool ok = true;
    RemovalWeights weight(w, p, s, u_max);
    for (size_t k = k0; k < k1 && ok; ++k) {
      const double e = errors[k] + bound * weight(params[k]);
      ok = e <= tolerance;
      updated.push_back(e);
    }
    if (!ok || RemoveKnotH(p, w.knots, w.pw, u, 1, kInfinity, &scratch) != 1) {
      slot.blocked = true;  // until a removal nearby changes its bound or its points' errors
      continue;
    }
    std::copy(updated.begin(), updated.end(), errors.begin() + k0);
    const int before = w.ids[r - 1];  // the slot in front of the removed one survives
    std::pair<int, int> changed;
    list.CommitRemoval(w, rational, &changed);
    // Re-queue the knots whose bound may have changed, and the blocked ones whose test may have.
    int first = before, distance = 0;
    while (distance < TestReach(p) && list.slot(first).prev >= 0) {
      first = list.slot(first).prev, ++distance;
    }
    for (int cur = first, offset = -distance; cur >= 0 && offset <= TestReach(p) + 1;
         cur = list.slot(cur).next, ++offset) {
      if (!list.IsKnotEnd(cur)) continue;
      const bool near = offset >= -BoundReach(p) && offset <= BoundReach(p) + 1;
      if (near && list.slot(cur).queued && SameBound(p, offset, changed)) continue;
      if (near || (list.slot(cur).blocked && !same_test(cur, offset, k0, k1))) enqueue(cur);
    }
  }
  std::vector<double> knots;
  HPoints pw;
  list.Export(&knots, &pw);
  return FromHomogeneous(p, std::move(knots), pw, rational);
}

}  // namespace pbdvr::nurbs::internal
