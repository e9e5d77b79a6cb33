#include "pbdvr/nurbs/basis.h"

#include <algorithm>

#include "pbdvr/nurbs/basis_loop.h"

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

using internal::AtCompileTimeDegree;
using internal::BasisFunctionsLoop;

void BasisFunctionsInto(int span, double u, int degree, const double* knots, double* basis,
                        double* scratch) {
  double* left = scratch;
  double* right = scratch + degree + 1;
  AtCompileTimeDegree<5>(degree, [&](auto p) {
    BasisFunctionsLoop<decltype(p)::value>(span, u, degree, knots, basis, left, right);
  });
}

std::vector<double> BasisFunctions(int span, double u, int degree,
                                   const std::vector<double>& knots) {
  std::vector<double> basis(degree + 1), scratch(2 * (degree + 1));
  BasisFunctionsInto(span, u, degree, knots.data(), basis.data(), scratch.data());
  return basis;
}

int BasisDerivativesScratch(int degree) { return (degree + 1) * (degree + 1) + 4 * (degree + 1); }

using internal::BasisDerivativesLoop;

void BasisDerivativesInto(int span, double u, int degree, int order, const double* knots,
                          double* ders, double* scratch) {
  AtCompileTimeDegree<5>(degree, [&](auto p) {
    BasisDerivativesLoop<decltype(p)::value>(span, u, degree, order, knots, ders, scratch);
  });
}

Eigen::MatrixXd BasisDerivatives(int span, double u, int degree, int order,
                                 const std::vector<double>& knots) {
  std::vector<double> ders((order + 1) * (degree + 1)), scratch(BasisDerivativesScratch(degree));
  BasisDerivativesInto(span, u, degree, order, knots.data(), ders.data(), scratch.data());
  Eigen::MatrixXd out(order + 1, degree + 1);
  for (int k = 0; k <= order; ++k) {
    for (int j = 0; j <= degree; ++j) out(k, j) = ders[k * (degree + 1) + j];
  }
  return out;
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
