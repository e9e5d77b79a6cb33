#pragma once
// One curve fitted to demonstrations (`pbdvr nurbs fit`): their points ordered
// (demo_points.h), then least squares with a chosen number of control points or the fit within
// an error bound (fit.h).

#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/nurbs/curve.h"
#include "pbdvr/nurbs/demo_points.h"
#include "pbdvr/nurbs/fit.h"

namespace pbdvr::nurbs {

enum class DemoFitMethod { kLeastSquares, kErrorBound };
inline constexpr EnumName<DemoFitMethod> kDemoFitMethodNames[] = {
    {DemoFitMethod::kLeastSquares, "lsq"}, {DemoFitMethod::kErrorBound, "errbound"}};
// The method's option name ("lsq", "errbound"); empty for a value outside the enum.
inline std::string_view ToString(DemoFitMethod m) { return NameOf(m, kDemoFitMethodNames); }

// Neither fit's size has a default (the caller chooses it). `lsq`'s degree and
// parameterization serve both fits. The order defaults to the thesis's "distance"; the learn
// stage (traj::FitStageOptions) defaults to "arclength", which copes with paths that come back
// toward their start.
struct DemoFitOptions {
  DemoFitMethod method = DemoFitMethod::kLeastSquares;
  PointOrder order = PointOrder::kDistance;
  LeastSquaresOptions lsq = [] {
    LeastSquaresOptions o;
    o.num_control_points = 0;  // required with method lsq
    return o;
  }();
  double tolerance_m = 0.0;  // errbound: the bound E, required with method errbound (m)
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
  // The error-bounded fit's options: lsq's degree and parameterization, tolerance_m.
  ErrorBoundOptions ErrorBound() const;
};

// Throws pbdvr::Error as OrderDemonstrationPoints does, and for options that fail Check().
FitResult FitDemonstrations(const DemoFitOptions& options, const std::vector<Points>& demos);

}  // namespace pbdvr::nurbs
