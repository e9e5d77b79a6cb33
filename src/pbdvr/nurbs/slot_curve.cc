#include "pbdvr/nurbs/slot_curve.h"

#include "pbdvr/core/error.h"

namespace pbdvr::nurbs::internal {

SlotCurve::SlotCurve(int degree, const std::vector<double>& knots, const HPoints& pw)
    : p_(degree), u_min_(knots.front()), u_max_(knots.back()) {
  const int count = static_cast<int>(knots.size());
  slots_.resize(count);
  for (int i = 0; i < count; ++i) {
    slots_[i].knot = knots[i];
    if (i < static_cast<int>(pw.size())) slots_[i].pw = pw[i];
    slots_[i].prev = i - 1;
    slots_[i].next = i + 1 < count ? i + 1 : -1;
  }
}

bool SlotCurve::IsKnotEnd(int id) const {
  const Slot& s = slots_[id];
  return s.alive && s.knot > u_min_ && s.knot < u_max_ && s.next >= 0 &&
         slots_[s.next].knot != s.knot;
}

Window SlotCurve::Cut(int id, int back, int fwd) const {
  Window w;
  CutInto(id, back, fwd, &w);
  return w;
}

void SlotCurve::CutInto(int id, int back, int fwd, Window* w) const {
  int first = id, last = id;
  for (int k = 0; k < back && slots_[first].prev >= 0; ++k) first = slots_[first].prev;
  for (int k = 0; k < fwd && slots_[last].next >= 0; ++k) last = slots_[last].next;
  w->ids.clear();
  w->knots.clear();
  w->pw.clear();
  for (int cur = first;; cur = slots_[cur].next) {
    if (cur == id) w->r = static_cast<int>(w->ids.size());
    w->ids.push_back(cur);
    w->knots.push_back(slots_[cur].knot);
    if (cur == last) break;
  }
  const int points = static_cast<int>(w->ids.size()) - p_ - 1;
  for (int j = 0; j < points; ++j) w->pw.push_back(slots_[w->ids[j]].pw);
}

void SlotCurve::CommitRemoval(const Window& w, bool rational) {
  Slot& gone = slots_[w.ids[w.r]];
  gone.alive = false;
  if (gone.prev >= 0) slots_[gone.prev].next = gone.next;
  if (gone.next >= 0) slots_[gone.next].prev = gone.prev;
  for (size_t j = 0; j < w.pw.size(); ++j) {
    const int id = w.ids[static_cast<int>(j) < w.r ? j : j + 1];
    const Eigen::Vector4d& q = w.pw[j];
    const Eigen::Vector3d x = q.head<3>() / q[3];
    if (!x.allFinite()) Fail("knot removal: a control point is not finite");
    if (rational) {
      slots_[id].pw << q[3] * x, q[3];
    } else {
      slots_[id].pw << x, 1.0;
    }
  }
}

void SlotCurve::Replace(const Window& w, const std::vector<double>& knots, const HPoints& pw) {
  const int old_count = static_cast<int>(w.ids.size()), count = static_cast<int>(knots.size());
  // The window's last p + 1 slots keep their points (outside w.pw): they end the new run too.
  HPoints tail(p_ + 1);
  for (int j = 0; j <= p_; ++j) tail[j] = slots_[w.ids[old_count - p_ - 1 + j]].pw;
  std::vector<int> ids(w.ids.begin(), w.ids.begin() + std::min(old_count, count));
  int after = slots_[w.ids.back()].next;
  for (int j = count; j < old_count; ++j) slots_[w.ids[j]].alive = false;
  while (static_cast<int>(ids.size()) < count) {
    ids.push_back(static_cast<int>(slots_.size()));
    slots_.emplace_back();
  }
  for (int j = 0; j < count; ++j) {
    Slot& s = slots_[ids[j]];
    s.knot = knots[j];
    s.pw = j < count - p_ - 1 ? pw[j] : tail[j - (count - p_ - 1)];
    s.prev = j > 0 ? ids[j - 1] : slots_[w.ids.front()].prev;
    s.next = j + 1 < count ? ids[j + 1] : after;
  }
  if (slots_[ids.front()].prev >= 0) slots_[slots_[ids.front()].prev].next = ids.front();
  if (after >= 0) slots_[after].prev = ids.back();
}

void SlotCurve::Export(std::vector<double>* knots, HPoints* pw) const {
  knots->clear();
  pw->clear();
  for (int id = head(); id >= 0; id = slots_[id].next) knots->push_back(slots_[id].knot);
  const int points = static_cast<int>(knots->size()) - p_ - 1;
  for (int id = head(); static_cast<int>(pw->size()) < points; id = slots_[id].next) {
    pw->push_back(slots_[id].pw);
  }
}

}  // namespace pbdvr::nurbs::internal
