#include "pbdvr/nurbs/slot_curve.h"

#include <algorithm>
#include <cstring>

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

Window SlotCurve::Cut(int id, int back, int fwd) const {
  Window w;
  CutInto(id, back, fwd, &w);
  return w;
}

void SlotCurve::CutInto(int id, int back, int fwd, Window* w) const {
  // Sized once and filled by index (the removal cuts millions of windows of a dozen slots).
  int first = id, before = 0;
  while (before < back && slots_[first].prev >= 0) first = slots_[first].prev, ++before;
  const int most = before + fwd + 1;
  w->ids.resize(most);  // (RemoveKnotH may have shortened knots: size each one)
  w->knots.resize(most);
  int count = 0;
  for (int cur = first;; cur = slots_[cur].next) {
    w->ids[count] = cur;
    w->knots[count] = slots_[cur].knot;
    ++count;
    if (count == most || slots_[cur].next < 0) break;
  }
  w->ids.resize(count);
  w->knots.resize(count);
  w->r = before;
  const int points = std::max(0, count - p_ - 1);
  w->pw.resize(points);
  for (int j = 0; j < points; ++j) w->pw[j] = slots_[w->ids[j]].pw;
}

void SlotCurve::CommitRemoval(const Window& w, bool rational, std::pair<int, int>* changed) {
  Slot& gone = slots_[w.ids[w.r]];
  gone.alive = false;
  if (gone.prev >= 0) slots_[gone.prev].next = gone.next;
  if (gone.next >= 0) slots_[gone.next].prev = gone.prev;
  int first = 1, last = 0;
  for (size_t j = 0; j < w.pw.size(); ++j) {
    const int local = static_cast<int>(j) < w.r ? static_cast<int>(j) : static_cast<int>(j) + 1;
    const int id = w.ids[local];
    const Eigen::Vector4d& q = w.pw[j];
    const Eigen::Vector3d x = q.head<3>() / q[3];
    if (!x.allFinite()) Fail("knot removal: a control point is not finite");
    Eigen::Vector4d stored;
    if (rational) {
      stored << q[3] * x, q[3];
    } else {
      stored << x, 1.0;
    }
    if (changed && std::memcmp(stored.data(), slots_[id].pw.data(), sizeof(double) * 4) != 0) {
      // Places after the removed slot move up by one.
      const int place = local < w.r ? local - (w.r - 1) : local - w.r;
      if (first > last) first = last = place;
      first = std::min(first, place), last = std::max(last, place);
    }
    slots_[id].pw = stored;
  }
  if (changed) *changed = {first, last};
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
