#pragma once
// B-spline basis functions on a knot vector (Piegl & Tiller, "The NURBS Book", A2.1-A2.3).
// Knot vectors are non-decreasing; spans are half-open [u_i, u_{i+1}) except the last non-empty
// span, which also holds the right end of the domain.

#include <vector>

#include <Eigen/Core>

namespace pbdvr::nurbs {

// Index i of the knot span with knots[i] <= u < knots[i+1] (A2.1), for a curve with
// num_control_points control points of `degree`; u is clamped to the domain.
int FindSpan(int degree, const std::vector<double>& knots, int num_control_points, double u);

// The degree+1 non-zero basis functions N_{span-degree..span, degree}(u) (A2.2).
std::vector<double> BasisFunctions(int span, double u, int degree,
                                   const std::vector<double>& knots);

// The same into basis[0..degree] without allocating; scratch holds 2 (degree + 1) doubles.
void BasisFunctionsInto(int span, double u, int degree, const double* knots, double* basis,
                        double* scratch);

// Basis functions and their derivatives up to order `order` (A2.3): row k holds the k-th
// derivatives of N_{span-degree..span}; rows beyond `degree` are zero.
Eigen::MatrixXd BasisDerivatives(int span, double u, int degree, int order,
                                 const std::vector<double>& knots);

// The same into ders (row-major, (order + 1) x (degree + 1)) without allocating; scratch holds
// BasisDerivativesScratch(degree) doubles.
int BasisDerivativesScratch(int degree);
void BasisDerivativesInto(int span, double u, int degree, int order, const double* knots,
                          double* ders, double* scratch);

// A clamped knot vector of `degree` for `num_control_points` control points with the interior
// knots equally spaced on [0, 1].
std::vector<double> UniformClampedKnots(int degree, int num_control_points);

}  // namespace pbdvr::nurbs
