#include "pbdvr/nurbs/demo_fit.h"

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/nurbs/demo_points.h"

namespace pbdvr::nurbs {

std::string DemoFitOptions::Check() const {
  // The messages name the flags of `pbdvr nurbs fit`, where these options are set.
  if (ToString(method).empty()) return "nurbs method must be lsq or errbound";
  if (ToString(order).empty()) return "nurbs order must be distance or arclength";
  if (method == DemoFitMethod::kLeastSquares) {
    if (lsq.num_control_points <= 0) return "--method lsq needs --control-points N";
    return lsq.Check();
  }
  if (!(tolerance_m > 0.0)) {
    return fmt::format("--method errbound needs --tolerance E > 0 (got {})", tolerance_m);
  }
  return ErrorBound().Check();
}

void DemoFitOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.AddEnum(s, "method", &method, kDemoFitMethodNames,
            "lsq: least squares with a set number of control points; errbound: global "
            "approximation within the error bound --tolerance");
  r.Add(s, "degree", &lsq.degree, "curve degree p");
  r.Add(s, "control_points", &lsq.num_control_points, "lsq: number of control points");
  r.Add(s, "tolerance", &tolerance_m, "errbound: error bound E (m)");
  r.AddEnum(s, "order", &order, kPointOrderNames,
            "distance: sort all points by distance from the start (thesis 4.3.3); arclength: "
            "each point at its normalized arc length within its demo");
  r.AddEnum(s, "parameterization", &lsq.parameterization, kChordOrCentripetalNames,
            "parameters of the sorted points (order distance)");
  r.Add(s, "parameter_correction", &lsq.parameter_correction_iterations,
        "lsq: re-project the points and refit this many times (0: off)");
  r.AddEnum(s, "knot_placement", &lsq.knot_placement, kKnotPlacementNames,
            "lsq: eq. 9.69 centered (reversal-symmetric) or as printed");
}

ErrorBoundOptions DemoFitOptions::ErrorBound() const {
  ErrorBoundOptions o;
  o.degree = lsq.degree;
  o.tolerance_m = tolerance_m;
  o.parameterization = lsq.parameterization;
  return o;
}

FitResult FitDemonstrations(const DemoFitOptions& options, const std::vector<Points>& demos) {
  if (const std::string why = options.Check(); !why.empty()) Fail("{}", why);
  const OrderedPoints pts = OrderDemonstrationPoints(demos, options.order);
  return options.method == DemoFitMethod::kLeastSquares
             ? FitLeastSquares(options.lsq, pts.points, pts.params)
             : FitWithinErrorBound(options.ErrorBound(), pts.points, pts.params);
}

}  // namespace pbdvr::nurbs
