#pragma once
// Curve fitting (thesis 4.3.3; Piegl & Tiller chapter 9):
// - global interpolation through points (9.2.1/9.2.2, chord-length or centripetal parameters,
//   optional end tangents), used for via points;
// - least-squares approximation with clamped ends Q0 = C(0), Qf = C(1) and the other points
//   fitted in the least-squares sense (eq. 4.9 / P&T 9.4.1), knots by P&T eq. 9.68-9.69, solved
//   as banded sparse normal equations (Eigen SimplicialLDLT);
// - global approximation within an error bound E (P&T 9.4.4): from the piecewise-linear curve
//   through the data, for each degree remove as many knots as the bound allows, raise the degree,
//   refit, re-project; a final least-squares refit; the result is checked against E (and refined
//   with extra knots until it holds). The removal keeps the bounds in a priority queue (P&T
//   A9.1) over a linked list of knots, O(n log n) for n knots (knot_removal.h).
// Fitted curves are non-rational, clamped, on the domain [0, 1].

#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/nurbs/curve.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::nurbs {

// Parameters u_k in [0, 1] for points: chord length (P&T 9.5), centripetal (9.6) or uniform
// (equally spaced).
enum class Parameterization { kChord, kCentripetal, kUniform };
inline constexpr EnumName<Parameterization> kParameterizationNames[] = {
    {Parameterization::kChord, "chord"},
    {Parameterization::kCentripetal, "centripetal"},
    {Parameterization::kUniform, "uniform"}};
// The choices of the interpolation and of `pbdvr nurbs fit` (no uniform).
inline constexpr EnumNames<Parameterization> kChordOrCentripetalNames{kParameterizationNames, 2};
// The option name ("chord", "centripetal", "uniform"); empty for a value outside the enum.
inline std::string_view ToString(Parameterization p) { return NameOf(p, kParameterizationNames); }

// Throws pbdvr::Error when all points coincide.
std::vector<double> ParameterizePoints(const Points& points, Parameterization method);

struct InterpolationOptions {
  int degree = 3;  // curve degree p (reduced to #points - 1 if needed)
  Parameterization parameterization = Parameterization::kChord;  // chord | centripetal
  bool use_end_tangents = false;  // also match start_tangent / end_tangent (P&T 9.2.2)
  Eigen::Vector3d start_tangent = Eigen::Vector3d::Zero();  // dC/du at u = 0 (m)
  Eigen::Vector3d end_tangent = Eigen::Vector3d::Zero();    // dC/du at u = 1 (m)
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

// A curve through every point (at least 2 points; consecutive coincident points are an error).
Curve Interpolate(const InterpolationOptions& options, const Points& points);

enum class FitStatus {
  kOk,               // fitted; for error-bounded fits, every point within the tolerance
  kToleranceNotMet,  // error-bounded fit could not reach the tolerance (curve still returned)
};
// The status as a name in lower snake case (e.g. "tolerance_not_met"); empty for a value outside
// the enum.
std::string_view ToString(FitStatus status);

struct FitResult {
  FitStatus status = FitStatus::kOk;
  std::string message;
  Curve curve;
  std::vector<double> params;  // the parameter of each input point after the fit
  int num_control_points = 0;
  double max_error_m = 0.0;     // largest distance from a point to the curve (projection)
  double rms_error_m = 0.0;     // RMS of those distances
  int iterations = 0;           // parameter-correction passes or refinement passes used
  std::string summary() const;  // one line
};

// Interior knots of the least-squares fit (LeastSquaresOptions::knot_placement).
enum class KnotPlacement { kCentered, kPiegl };
inline constexpr EnumName<KnotPlacement> kKnotPlacementNames[] = {
    {KnotPlacement::kCentered, "centered"}, {KnotPlacement::kPiegl, "piegl"}};
inline std::string_view ToString(KnotPlacement k) { return NameOf(k, kKnotPlacementNames); }

struct LeastSquaresOptions {
  int degree = 3;               // curve degree p
  int num_control_points = 10;  // n + 1, at least p + 1 and at most the point count
  // Ignored when params are given.
  Parameterization parameterization = Parameterization::kChord;
  // Parameter correction (off by default): after each fit every point is re-projected onto the
  // curve and the fit repeated with the new parameters (P&T 9.4.1 remark); ends stay at 0 and 1.
  int parameter_correction_iterations = 0;
  // Interior knots: "centered" (default) places knot j at the data parameters interpolated at
  // index j d - 1/2, the mirror-symmetric form of eq. 9.69, so that reversing the points gives
  // exactly the reversed curve; "piegl" is eq. 9.69 as printed (index j d - 1).
  KnotPlacement knot_placement = KnotPlacement::kCentered;
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

// Least-squares fit of points (at least num_control_points of them; the first and last are
// interpolated). `params` (optional) gives each point's parameter in [0, 1], non-decreasing,
// first 0 and last 1; otherwise they come from options.parameterization. Throws pbdvr::Error on
// NaN/Inf, too few points, all-coincident points or a singular system (too few parameters in
// some knot span).
FitResult FitLeastSquares(const LeastSquaresOptions& options, const Points& points,
                          const std::vector<double>& params = {});

// Knots for the least-squares fit (P&T eq. 9.68-9.69): d = (m+1)/(n-p+1), interior knot
// u_{p+j} = (1-a) u_{i-1} + a u_i with i = int(j d), a = j d - i, j = 1..n-p.
std::vector<double> LeastSquaresKnots(const std::vector<double>& params, int degree,
                                      int num_control_points);
// The same with the centered placement (index j d - 1/2 instead of j d - 1; see
// LeastSquaresOptions::knot_placement).
std::vector<double> CenteredLeastSquaresKnots(const std::vector<double>& params, int degree,
                                              int num_control_points);

struct ErrorBoundOptions {
  int degree = 3;             // final curve degree p
  double tolerance_m = 0.01;  // E: largest allowed distance of a point to the curve
  // Ignored when params are given.
  Parameterization parameterization = Parameterization::kChord;
  int max_refinements = 50;  // extra-knot passes if the final refit exceeds E
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

// Error-bounded global approximation (P&T 9.4.4). The returned curve keeps every point within
// options.tolerance_m (checked by projection; status kToleranceNotMet only if even the
// refinements could not reach it). Points with equal parameters (several demonstrations) are
// allowed: the starting polyline goes through their mean.
FitResult FitWithinErrorBound(const ErrorBoundOptions& options, const Points& points,
                              const std::vector<double>& params = {});

// Distances from each point to the curve (closest-point projection), largest and RMS.
struct Deviation {
  double max_m = 0.0;
  double rms_m = 0.0;
  int worst_index = -1;
};
Deviation MeasureDeviation(const Curve& curve, const Points& points);

}  // namespace pbdvr::nurbs
