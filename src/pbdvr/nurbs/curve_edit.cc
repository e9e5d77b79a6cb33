// Knot insertion (A5.1), knot removal (A5.8) and degree elevation of NURBS curves.

#include <algorithm>
#include <cmath>

#include "pbdvr/core/error.h"
#include "pbdvr/nurbs/basis.h"
#include "pbdvr/nurbs/curve.h"
#include "pbdvr/nurbs/homogeneous.h"
#include "pbdvr/nurbs/knot_removal.h"
#include "pbdvr/nurbs/slot_curve.h"

namespace pbdvr::nurbs {
namespace internal {

int Multiplicity(const std::vector<double>& knots, double u) {
  return static_cast<int>(std::count(knots.begin(), knots.end(), u));
}

int LastIndexOf(const std::vector<double>& knots, double u) {
  for (int i = static_cast<int>(knots.size()) - 1; i >= 0; --i) {
    if (knots[i] == u) return i;
  }
  return -1;
}

}  // namespace internal

namespace {

using internal::HPoints;
using internal::LastIndexOf;
using internal::Multiplicity;
using internal::RemoveKnotH;

// A5.1 on homogeneous points: inserts u `r` times (span k, existing multiplicity s).
void InsertKnotH(int p, std::vector<double>& knots, HPoints& pw, double u, int r) {
  const int n = static_cast<int>(pw.size()) - 1;
  const int k = FindSpan(p, knots, n + 1, u);
  const int s = Multiplicity(knots, u);
  const int mp = n + p + 1;
  std::vector<double> uq(mp + r + 1);
  for (int i = 0; i <= k; ++i) uq[i] = knots[i];
  for (int i = 1; i <= r; ++i) uq[k + i] = u;
  for (int i = k + 1; i <= mp; ++i) uq[i + r] = knots[i];
  HPoints qw(n + r + 1);
  for (int i = 0; i <= k - p; ++i) qw[i] = pw[i];
  for (int i = k - s; i <= n; ++i) qw[i + r] = pw[i];
  HPoints rw(p + 1);
  for (int i = 0; i <= p - s; ++i) rw[i] = pw[k - p + i];
  int l = 0;
  for (int j = 1; j <= r; ++j) {
    l = k - p + j;
    for (int i = 0; i <= p - j - s; ++i) {
      const double alpha = (u - knots[l + i]) / (knots[i + k + 1] - knots[l + i]);
      rw[i] = alpha * rw[i + 1] + (1.0 - alpha) * rw[i];
    }
    qw[l] = rw[0];
    qw[k + r - j - s] = rw[p - j - s];
  }
  for (int i = l + 1; i < k - s; ++i) qw[i] = rw[i - l];
  knots = std::move(uq);
  pw = std::move(qw);
}

// The last slot holding knot u, searching forward from slot `from` (which is before it).
int LastSlotOf(const internal::SlotCurve& list, int from, double u) {
  int id = from;
  while (list.slot(id).knot != u || list.slot(list.slot(id).next).knot == u) {
    id = list.slot(id).next;
  }
  return id;
}

double Binomial(int n, int k) {
  double b = 1.0;
  for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;
  return b;
}

}  // namespace

namespace internal {

// A5.8 on homogeneous points: tries to remove knot u (last index r, multiplicity s) `num`
// times with 4D tolerance `tol`; returns the number of removals done.
int RemoveKnotH(int p, std::vector<double>& knots, HPoints& pw, double u, int num, double tol,
                HPoints* scratch) {
  const int n = static_cast<int>(pw.size()) - 1;
  const int r = LastIndexOf(knots, u);
  const int s = Multiplicity(knots, u);
  const int m = n + p + 1;
  const int ord = p + 1;
  const int fout = (2 * r - s - p) / 2;
  int last = r - s, first = r - p;
  HPoints local;
  HPoints& temp = scratch ? *scratch : local;
  if (static_cast<int>(temp.size()) < 2 * p + 1) temp.resize(2 * p + 1);
  int t = 0;
  for (t = 0; t < num; ++t) {
    const int off = first - 1;
    temp[0] = pw[off];
    temp[last + 1 - off] = pw[last + 1];
    int i = first, j = last, ii = 1, jj = last - off;
    bool remove = false;
    while (j - i > t) {
      const double alfi = (u - knots[i]) / (knots[i + ord + t] - knots[i]);
      const double alfj = (u - knots[j - t]) / (knots[j + ord] - knots[j - t]);
      temp[ii] = (pw[i] - (1.0 - alfi) * temp[ii - 1]) / alfi;
      temp[jj] = (pw[j] - alfj * temp[jj + 1]) / (1.0 - alfj);
      ++i, ++ii, --j, --jj;
    }
    if (j - i < t) {
      remove = (temp[ii - 1] - temp[jj + 1]).norm() <= tol;
    } else {
      const double alfi = (u - knots[i]) / (knots[i + ord + t] - knots[i]);
      remove = (pw[i] - (alfi * temp[ii + t + 1] + (1.0 - alfi) * temp[ii - 1])).norm() <= tol;
    }
    if (!remove) break;
    i = first, j = last;
    while (j - i > t) {
      pw[i] = temp[i - off];
      pw[j] = temp[j - off];
      ++i, --j;
    }
    --first, ++last;
  }
  if (t == 0) return 0;
  for (int k = r + 1; k <= m; ++k) knots[k - t] = knots[k];
  int j = fout, i = j;
  for (int k = 1; k < t; ++k) {
    if (k % 2 == 1) {
      ++i;
    } else {
      --j;
    }
  }
  for (int k = i + 1; k <= n; ++k) pw[j++] = pw[k];
  knots.resize(knots.size() - t);
  pw.resize(pw.size() - t);
  return t;
}

double RemovalBoundH(int p, const std::vector<double>& knots, const HPoints& pw, double u,
                     HPoints* scratch) {
  const int r = LastIndexOf(knots, u);
  const int s = Multiplicity(knots, u);
  const int ord = p + 1, last = r - s, first = r - p, off = first - 1;
  HPoints local;
  HPoints& temp = scratch ? *scratch : local;
  if (static_cast<int>(temp.size()) < last + 2 - off) temp.resize(last + 2 - off);
  temp[0] = pw[off];
  temp[last + 1 - off] = pw[last + 1];
  int i = first, j = last, ii = 1, jj = last - off;
  while (j - i > 0) {
    const double alfi = (u - knots[i]) / (knots[i + ord] - knots[i]);
    const double alfj = (u - knots[j]) / (knots[j + ord] - knots[j]);
    temp[ii] = (pw[i] - (1.0 - alfi) * temp[ii - 1]) / alfi;
    temp[jj] = (pw[j] - alfj * temp[jj + 1]) / (1.0 - alfj);
    ++i, ++ii, --j, --jj;
  }
  if (j - i < 0) return (temp[ii - 1] - temp[jj + 1]).norm();
  const double alfi = (u - knots[i]) / (knots[i + ord] - knots[i]);
  return (pw[i] - (alfi * temp[ii + 1] + (1.0 - alfi) * temp[ii - 1])).norm();
}

}  // namespace internal

Curve Curve::InsertKnot(double u, int times) const {
  if (!(u > u_min() && u < u_max())) {
    Fail("knot insertion: u = {} is not inside the open domain ({}, {})", u, u_min(), u_max());
  }
  if (times < 1) Fail("knot insertion: times = {} must be at least 1", times);
  const int s = Multiplicity(knots_, u);
  const int r = std::min(times, degree_ - s);
  if (r <= 0) return *this;
  std::vector<double> knots = knots_;
  HPoints pw = internal::ToHomogeneous(*this);
  InsertKnotH(degree_, knots, pw, u, r);
  return internal::FromHomogeneous(degree_, std::move(knots), pw, is_rational());
}

Curve Curve::RemoveKnot(double u, int times, double tolerance, int* removed) const {
  const int s = Multiplicity(knots_, u);
  if (s == 0 || !(u > u_min() && u < u_max())) {
    Fail("knot removal: u = {} is not an interior knot", u);
  }
  std::vector<double> knots = knots_;
  HPoints pw = internal::ToHomogeneous(*this);
  // P&T (5.30): a 4D tolerance of d w_min / (1 + |P|_max) bounds the 3D deviation by d.
  double tol = tolerance;
  if (is_rational()) {
    double wmin = *std::min_element(weights_.begin(), weights_.end());
    double pmax = 0.0;
    for (const auto& p : points_) pmax = std::max(pmax, p.norm());
    tol = tolerance * wmin / (1.0 + pmax);
  }
  const int done = RemoveKnotH(degree_, knots, pw, u, std::min(times, s), tol);
  if (removed) *removed = done;
  if (done == 0) return *this;
  return internal::FromHomogeneous(degree_, std::move(knots), pw, is_rational());
}

double Curve::KnotRemovalErrorBound(double u) const {
  const int s = Multiplicity(knots_, u);
  if (s == 0 || !(u > u_min() && u < u_max())) {
    Fail("knot removal bound: u = {} is not an interior knot", u);
  }
  return internal::RemovalBoundH(degree_, knots_, internal::ToHomogeneous(*this), u);
}

Curve Curve::ElevateDegree(int times) const {
  if (times < 0) Fail("degree elevation: times = {} must not be negative", times);
  if (times == 0) return *this;
  const int p = degree_, ph = p + times;
  // Split into Bezier segments (every interior knot at multiplicity p), elevate each segment,
  // then remove the extra knots again: the curve is unchanged (P&T 5.5).
  // Each insertion and removal runs on a window of a slot list: the arithmetic of A5.1/A5.8 on
  // the whole arrays at O(p) instead of O(n) per knot.
  const auto interior = InteriorKnots(*this);
  std::vector<double> knots;
  HPoints pw;
  {
    internal::SlotCurve list(p, knots_, internal::ToHomogeneous(*this));
    int cursor = list.head();
    for (const auto& [u, mult] : interior) {
      if (mult >= p) continue;
      cursor = LastSlotOf(list, cursor, u);
      internal::Window w = list.Cut(cursor, 2 * p + 2, 2 * p + 2);
      InsertKnotH(p, w.knots, w.pw, u, p - mult);
      list.Replace(w, w.knots, w.pw);
      cursor = w.ids.front();
    }
    list.Export(&knots, &pw);
  }
  const int segments = static_cast<int>(interior.size()) + 1;
  HPoints out;
  out.reserve(segments * ph + 1);
  for (int seg = 0; seg < segments; ++seg) {
    for (int i = (seg == 0 ? 0 : 1); i <= ph; ++i) {
      Eigen::Vector4d q = Eigen::Vector4d::Zero();
      for (int j = std::max(0, i - times); j <= std::min(p, i); ++j) {
        q += Binomial(p, j) * Binomial(times, i - j) / Binomial(ph, i) * pw[seg * p + j];
      }
      out.push_back(q);
    }
  }
  std::vector<double> new_knots(ph + 1, u_min());
  for (const auto& [u, mult] : interior) new_knots.insert(new_knots.end(), ph, u);
  new_knots.insert(new_knots.end(), ph + 1, u_max());
  double scale = 1.0;
  for (const auto& q : out) scale = std::max(scale, q.norm());
  // Removal is exact in theory; round-off beyond 1e-9 leaves some knots: a valid, equal curve.
  internal::SlotCurve list(ph, new_knots, out);
  int cursor = list.head();
  for (const auto& [u, mult] : interior) {
    const int extra = ph - (mult + times);
    if (extra <= 0) continue;
    cursor = LastSlotOf(list, cursor, u);
    internal::Window w = list.Cut(cursor, 3 * ph + 3, 3 * ph + 3);
    RemoveKnotH(ph, w.knots, w.pw, u, extra, 1e-9 * scale);
    list.Replace(w, w.knots, w.pw);
    cursor = w.ids.front();
  }
  list.Export(&new_knots, &out);
  return internal::FromHomogeneous(ph, std::move(new_knots), out, is_rational());
}

}  // namespace pbdvr::nurbs
