#pragma once
// Curves with known geometry shared by the nurbs tests.

#include <cmath>

#include "pbdvr/core/random.h"
#include "pbdvr/nurbs/curve.h"

namespace pbdvr::nurbs::testing {

// A quarter circle of radius r in the xy plane as a rational quadratic Bezier (P&T 7.2).
inline Curve QuarterCircle(double r) {
  return Curve(2, {0, 0, 0, 1, 1, 1}, {{r, 0, 0}, {r, r, 0}, {0, r, 0}},
               {1.0, std::sqrt(0.5), 1.0});
}

// A full circle of radius r: four quarters joined with double knots (rational, C1).
inline Curve FullCircle(double r) {
  const double w = std::sqrt(0.5);
  return Curve(2, {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1},
               {{r, 0, 0},
                {r, r, 0},
                {0, r, 0},
                {-r, r, 0},
                {-r, 0, 0},
                {-r, -r, 0},
                {0, -r, 0},
                {r, -r, 0},
                {r, 0, 0}},
               {1, w, 1, w, 1, w, 1, w, 1});
}

// A random non-rational (or rational) curve with uneven interior knots.
inline Curve RandomCurve(int degree, int count, uint64_t seed, bool rational = false) {
  Rng rng(seed);
  std::vector<double> interior;
  for (int i = 0; i < count - degree - 1; ++i) interior.push_back(rng.Uniform(0.05, 0.95));
  std::sort(interior.begin(), interior.end());
  std::vector<double> knots(degree + 1, 0.0);
  knots.insert(knots.end(), interior.begin(), interior.end());
  knots.insert(knots.end(), degree + 1, 1.0);
  Points pts;
  std::vector<double> w;
  for (int i = 0; i < count; ++i) {
    pts.push_back(rng.UniformVector3(-1, 1));
    if (rational) w.push_back(rng.Uniform(0.5, 2.0));
  }
  return Curve(degree, knots, pts, w);
}

}  // namespace pbdvr::nurbs::testing
