#include "pbdvr/nurbs/curve_split.h"

#include <cmath>

#include "pbdvr/core/error.h"

namespace pbdvr::nurbs {

std::pair<Curve, Curve> SplitCurve(const Curve& curve, double u) {
  const int p = curve.degree();
  if (!(u > curve.u_min() && u < curve.u_max())) Fail("SplitCurve: u = {} not interior", u);
  int existing = 0;
  for (double k : curve.knots()) existing += std::abs(k - u) < 1e-12 ? 1 : 0;
  const Curve c = existing < p ? curve.InsertKnot(u, p - existing) : curve;
  const auto& knots = c.knots();
  size_t r = 0;
  while (r < knots.size() && !(std::abs(knots[r] - u) < 1e-12)) ++r;
  const size_t P = static_cast<size_t>(p);
  std::vector<double> lk(knots.begin(), knots.begin() + static_cast<long>(r + P));
  lk.push_back(u);
  for (double& k : lk) k = std::abs(k - u) < 1e-12 ? u : k;
  std::vector<double> rk{u};
  rk.insert(rk.end(), knots.begin() + static_cast<long>(r), knots.end());
  for (double& k : rk) k = std::abs(k - u) < 1e-12 ? u : k;
  const auto& pts = c.control_points();
  const auto& w = c.weights();
  Points lp(pts.begin(), pts.begin() + static_cast<long>(r));
  std::vector<double> lw(w.begin(), w.begin() + static_cast<long>(r));
  Points rp(pts.begin() + static_cast<long>(r - 1), pts.end());
  std::vector<double> rw(w.begin() + static_cast<long>(r - 1), w.end());
  return {Curve(p, lk, lp, lw), Curve(p, rk, rp, rw)};
}

Curve JoinCurves(const std::vector<Curve>& pieces) {
  if (pieces.empty()) Fail("JoinCurves: no pieces");
  const int p = pieces.front().degree();
  std::vector<double> knots = pieces.front().knots();
  Points pts = pieces.front().control_points();
  std::vector<double> w = pieces.front().weights();
  for (size_t i = 1; i < pieces.size(); ++i) {
    const Curve& c = pieces[i];
    if (c.degree() != p) Fail("JoinCurves: piece {} has degree {}, not {}", i, c.degree(), p);
    if (std::abs(c.u_min() - knots.back()) > 1e-12) Fail("JoinCurves: piece {} domain gap", i);
    if ((c.control_points().front() - pts.back()).norm() > 1e-9) {
      Fail("JoinCurves: piece {} does not start where the previous one ends", i);
    }
    const double join = knots.back();
    knots.pop_back();
    for (size_t k = static_cast<size_t>(p) + 1; k < c.knots().size(); ++k) {
      knots.push_back(c.knots()[k]);
    }
    (void)join;
    pts.insert(pts.end(), c.control_points().begin() + 1, c.control_points().end());
    w.insert(w.end(), c.weights().begin() + 1, c.weights().end());
  }
  return Curve(p, knots, pts, w);
}

}  // namespace pbdvr::nurbs
