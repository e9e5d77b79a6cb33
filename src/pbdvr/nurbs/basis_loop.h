#pragma once
// Internal: A2.2 and A2.3 as inline templates, for loops that evaluate them millions of times
// (the least-squares assembly, the projections) and gain from inlining them; basis.cc's
// BasisFunctionsInto and BasisDerivativesInto run this same code, so all give the same bits.

#include <algorithm>
#include <type_traits>
#include <utility>

namespace pbdvr::nurbs::internal {

// Calls f(std::integral_constant<int, P>{}) with P = degree when 1 <= degree <= kMax, the loops
// unrolled at that degree, and with P = 0, the run-time degree, otherwise: the one place a
// run-time degree picks a template instance.
template <int kMax, typename F>
inline void AtCompileTimeDegree(int degree, F&& f) {
  if constexpr (kMax == 0) {
    f(std::integral_constant<int, 0>{});
  } else if (degree == kMax) {
    f(std::integral_constant<int, kMax>{});
  } else {
    AtCompileTimeDegree<kMax - 1>(degree, f);
  }
}

// A2.2, one loop for every degree. P > 0 fixes the degree at compile time, so the compiler
// unrolls it (the fits evaluate it millions of times at degree 3); P = 0 takes `degree` at run
// time. Either way the same operations in the same order, so the same bits. left and right hold
// degree + 1 doubles each.
template <int P>
inline void BasisFunctionsLoop(int span, double u, int degree, const double* knots, double* basis,
                               double* left, double* right) {
  const int p = P > 0 ? P : degree;
  basis[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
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
}

// A2.3, as BasisFunctionsLoop: P > 0 fixes the degree at compile time (the projections call it
// millions of times at degree 3), P = 0 takes `degree`; the same operations either way.
template <int P>
inline void BasisDerivativesLoop(int span, double u, int degree, int order, const double* knots,
                                 double* ders, double* scratch) {
  const int p = P > 0 ? P : degree, cols = p + 1;
  double* ndu = scratch;  // (p+1) x (p+1), ndu[r * cols + c] = ndu(r, c)
  double* left = ndu + cols * cols;
  double* right = left + cols;
  double* a = right + cols;  // 2 x (p+1)
  const auto N = [&](int r, int c) -> double& { return ndu[r * cols + c]; };
  const auto A = [&](int r, int c) -> double& { return a[r * cols + c]; };
  std::fill(ders, ders + (order + 1) * cols, 0.0);
  N(0, 0) = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      N(j, r) = right[r + 1] + left[j - r];  // lower triangle: knot differences
      const double temp = N(r, j - 1) / N(j, r);
      N(r, j) = saved + right[r + 1] * temp;  // upper triangle: basis functions
      saved = left[j - r] * temp;
    }
    N(j, j) = saved;
  }
  for (int j = 0; j <= p; ++j) ders[j] = N(j, p);
  const int top = std::min(order, p);
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    A(0, 0) = 1.0;
    for (int k = 1; k <= top; ++k) {
      double d = 0.0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        A(s2, 0) = A(s1, 0) / N(pk + 1, rk);
        d = A(s2, 0) * N(rk, pk);
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        A(s2, j) = (A(s1, j) - A(s1, j - 1)) / N(pk + 1, rk + j);
        d += A(s2, j) * N(rk + j, pk);
      }
      if (r <= pk) {
        A(s2, k) = -A(s1, k - 1) / N(pk + 1, r);
        d += A(s2, k) * N(r, pk);
      }
      ders[k * cols + r] = d;
      std::swap(s1, s2);
    }
  }
  double factor = p;
  for (int k = 1; k <= top; ++k) {
    for (int j = 0; j <= p; ++j) ders[k * cols + j] *= factor;
    factor *= (p - k);
  }
}

}  // namespace pbdvr::nurbs::internal
