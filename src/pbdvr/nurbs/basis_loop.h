#pragma once
// Internal: A2.2 as an inline template, for loops that evaluate it millions of times (the
// least-squares assembly) and gain from inlining it; basis.cc's BasisFunctionsInto is this same
// code, so both give the same bits.

namespace pbdvr::nurbs::internal {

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

}  // namespace pbdvr::nurbs::internal
