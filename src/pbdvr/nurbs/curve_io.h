#pragma once
// NURBS curve JSON (DESIGN.md): {"degree": p, "knots": [...], "control_points": [[x,y,z],...],
// "weights": [...]}; weights optional (all 1 when absent) and written only for rational curves.

#include <string>

#include "pbdvr/core/json.h"
#include "pbdvr/nurbs/curve.h"

namespace pbdvr::nurbs {

Json CurveToJson(const Curve& curve);
// Throws pbdvr::Error naming `source` and the offending key ("curve.json: 'knots[3]': ...").
Curve CurveFromJson(const Json& j, const std::string& source);
Curve ReadCurveJson(const std::string& path);
void WriteCurveJson(const std::string& path, const Curve& curve);  // atomic

}  // namespace pbdvr::nurbs
