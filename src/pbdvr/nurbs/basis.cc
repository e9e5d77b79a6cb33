#include "pbdvr/nurbs/basis.h"

#include <algorithm>

namespace pbdvr::nurbs {

int FindSpan(int degree, const std::vector<double>& knots, int num_control_points, double u) {
  const int n = num_control_points - 1;
  if (u >= knots[n + 1]) {
    // The right end belongs to the last non-empty span.
    int span = n;
    while (span > degree && knots[span] >= knots[span + 1]) --span;
    return span;
  }
  if (u <= knots[degree]) {
    int span = degree;
    while (span < n && knots[span + 1] <= u) ++span;
    return span;
  }
  // Binary search for knots[low] <= u < knots[low + 1] (A2.1).
  int low = degree, high = n + 1;
  while (high - low > 1) {
    const int mid = (low + high) / 2;
    if (u < knots[mid]) {
      high = mid;
    } else {
      low = mid;
    }
  }
  return low;
}

std::vector<double> BasisFunctions(int span, double u, int degree,
                                   const std::vector<double>& knots) {
  std::vector<double> basis(degree + 1), left(degree + 1), right(degree + 1);
  basis[0] = 1.0;
  for (int j = 1; j <= degree; ++j) {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = basis[r] / (right[r + 1] + left[j - r]);
      basis[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    basis[j] = saved;
  }
  return basis;
}

Eigen::MatrixXd BasisDerivatives(int span, double u, int degree, int order,
                                 const std::vector<double>& knots) {
  const int p = degree;
  Eigen::MatrixXd ders = Eigen::MatrixXd::Zero(order + 1, p + 1);
  Eigen::MatrixXd ndu(p + 1, p + 1);
  std::vector<double> left(p + 1), right(p + 1);
  ndu(0, 0) = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu(j, r) = right[r + 1] + left[j - r];  // lower triangle: knot differences
      const double temp = ndu(r, j - 1) / ndu(j, r);
      ndu(r, j) = saved + right[r + 1] * temp;  // upper triangle: basis functions
      saved = left[j - r] * temp;
    }
    ndu(j, j) = saved;
  }
  for (int j = 0; j <= p; ++j) ders(0, j) = ndu(j, p);
  const int top = std::min(order, p);
  Eigen::MatrixXd a(2, p + 1);
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a(0, 0) = 1.0;
    for (int k = 1; k <= top; ++k) {
      double d = 0.0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a(s2, 0) = a(s1, 0) / ndu(pk + 1, rk);
        d = a(s2, 0) * ndu(rk, pk);
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a(s2, j) = (a(s1, j) - a(s1, j - 1)) / ndu(pk + 1, rk + j);
        d += a(s2, j) * ndu(rk + j, pk);
      }
      if (r <= pk) {
        a(s2, k) = -a(s1, k - 1) / ndu(pk + 1, r);
        d += a(s2, k) * ndu(r, pk);
      }
      ders(k, r) = d;
      std::swap(s1, s2);
    }
  }
  double factor = p;
  for (int k = 1; k <= top; ++k) {
    ders.row(k) *= factor;
    factor *= (p - k);
  }
  return ders;
}

std::vector<double> UniformClampedKnots(int degree, int num_control_points) {
  const int n = num_control_points - 1;
  std::vector<double> knots(n + degree + 2, 0.0);
  const int interior = n - degree;
  for (int j = 1; j <= interior; ++j) knots[degree + j] = static_cast<double>(j) / (interior + 1);
  for (int j = n + 1; j < n + degree + 2; ++j) knots[j] = 1.0;
  return knots;
}

}  // namespace pbdvr::nurbs
