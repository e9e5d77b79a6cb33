# NURBS curves (thesis 4.3.3, appendix A): evaluation, knots, fitting, JSON I/O.
pbdvr_add_library(nurbs
  SOURCES basis.cc curve.cc curve_edit.cc curve_split.cc curve_measure.cc curve_io.cc interpolate.cc
          least_squares.cc error_bound.cc knot_removal.cc slot_curve.cc
          demo_points.cc demo_fit.cc
  DEPS pbdvr_core Eigen3::Eigen)
