#pragma once
// Internal: a clamped curve as a linked list of knot slots, for long runs of local knot edits
// (removal, insertion) that would each cost O(n) copies on plain arrays.
//
// Slot i holds knot u_i and, for i <= n, control point P_i (homogeneous); the last p + 1 slots
// hold only end knots. An edit cuts a window of consecutive slots out as plain arrays (the form
// A5.1/A5.8 work on), runs the array algorithm on it and puts the result back: the arithmetic is
// exactly that of the algorithm on the whole arrays, at O(window) cost.

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/nurbs/homogeneous.h"

namespace pbdvr::nurbs::internal {

struct Slot {
  Eigen::Vector4d pw = Eigen::Vector4d::Zero();
  double knot = 0.0;
  double bound = 0.0;
  int prev = -1, next = -1;
  bool alive = true;     // false once unlinked
  bool blocked = false;  // for the greedy removal: failed its error test
  bool queued = false;   // for the greedy removal: in its queue, with `bound` as its key
};

// Consecutive slots copied out.
struct Window {
  std::vector<int> ids;       // slot ids in order
  std::vector<double> knots;  // their knots
  HPoints pw;                 // the points of the first ids.size() - p - 1 slots
  int r = 0;                  // local index of the slot the window was cut around
};

class SlotCurve {
 public:
  SlotCurve(int degree, const std::vector<double>& knots, const HPoints& pw);

  int degree() const { return p_; }
  double u_min() const { return u_min_; }
  double u_max() const { return u_max_; }
  int head() const { return 0; }  // slot 0 (an end knot) is never unlinked
  Slot& slot(int id) { return slots_[id]; }
  const Slot& slot(int id) const { return slots_[id]; }

  // The last slot of a distinct interior knot? (Inline: the removal asks it of every slot it
  // walks past.)
  bool IsKnotEnd(int id) const {
    const Slot& s = slots_[id];
    return s.alive && s.knot > u_min_ && s.knot < u_max_ && s.next >= 0 &&
           slots_[s.next].knot != s.knot;
  }
  // Slots from `back` before `id` to `fwd` after it (fewer at the ends of the list).
  Window Cut(int id, int back, int fwd) const;
  // The same into *w, reusing its buffers.
  void CutInto(int id, int back, int fwd, Window* w) const;
  // A5.8 removed the knot at w.r once on the window (w.knots, w.pw updated): unlinks slot
  // ids[r] and stores the window's new points in the surviving slots (so every other slot keeps
  // its knot, and queue entries keyed by slot stay valid). `rational` keeps weights; otherwise
  // points are stored as x / w with weight 1 (as a non-rational Curve would hold them).
  // `changed` (optional): the first and last place, counted from slot ids[r - 1] (0) in the new
  // list, of the slots whose point changed bit for bit (first > last when none did).
  void CommitRemoval(const Window& w, bool rational, std::pair<int, int>* changed = nullptr);
  // The window's slots replaced by knots/pw (any length): slot ids are reused in order, added or
  // unlinked at the window's end.
  void Replace(const Window& w, const std::vector<double>& knots, const HPoints& pw);
  // The whole curve as arrays.
  void Export(std::vector<double>* knots, HPoints* pw) const;

 private:
  int p_;
  double u_min_ = 0.0, u_max_ = 1.0;
  std::vector<Slot> slots_;
};

}  // namespace pbdvr::nurbs::internal
