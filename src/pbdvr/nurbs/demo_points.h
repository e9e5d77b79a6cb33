#pragma once
// Turning one or several demonstrations into one list of points to fit (thesis 4.3.3).
// - "distance": every point of every demonstration sorted by Euclidean distance from the start
//   point Q0 (the thesis's method; unsuitable for paths that come back toward the start);
//   parameters are then chosen by the fit (chord length over the sorted list).
// - "arclength": each point gets its normalized arc length within its own demonstration as its
//   parameter, and the points are sorted by it; this handles paths that come back.
// With several demonstrations, Q0 and Qf (the interpolated ends) are the means of the
// demonstrations' first and last points, prepended and appended to the list; with one
// demonstration they are its own first and last points.

#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/nurbs/curve.h"

namespace pbdvr::nurbs {

enum class PointOrder { kDistance, kArcLength };
inline constexpr EnumName<PointOrder> kPointOrderNames[] = {{PointOrder::kDistance, "distance"},
                                                            {PointOrder::kArcLength, "arclength"}};
// The order's option name ("distance", "arclength"); empty for a value outside the enum.
inline std::string_view ToString(PointOrder o) { return NameOf(o, kPointOrderNames); }

struct OrderedPoints {
  Points points;
  std::vector<double> params;  // empty for "distance" (the fit parameterizes the sorted list)
};

// Throws pbdvr::Error for a value outside the enum, no demonstration, an empty demonstration, or
// non-finite coordinates; a one-point demonstration is allowed only when others have more.
OrderedPoints OrderDemonstrationPoints(const std::vector<Points>& demos, PointOrder order);

}  // namespace pbdvr::nurbs
