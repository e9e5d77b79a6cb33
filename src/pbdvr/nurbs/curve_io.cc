#include "pbdvr/nurbs/curve_io.h"

#include <fmt/format.h>

#include "pbdvr/core/error.h"

namespace pbdvr::nurbs {

Json CurveToJson(const Curve& curve) {
  Json j;
  j["degree"] = curve.degree();
  j["knots"] = curve.knots();
  Json pts = Json::array();
  for (const auto& p : curve.control_points()) pts.push_back({p.x(), p.y(), p.z()});
  j["control_points"] = std::move(pts);
  if (curve.is_rational()) j["weights"] = curve.weights();
  return j;
}

Curve CurveFromJson(const Json& j, const std::string& source) {
  if (!j.is_object()) Fail("{}: a NURBS curve must be a JSON object", source);
  const Json& degree = JsonRequire(j, "degree", source);
  if (!degree.is_number_integer()) Fail("{}: 'degree': must be an integer", source);
  const Json& knots = JsonRequire(j, "knots", source);
  const Json& points = JsonRequire(j, "control_points", source);
  if (!knots.is_array()) Fail("{}: 'knots': must be an array", source);
  if (!points.is_array()) Fail("{}: 'control_points': must be an array", source);
  auto number = [&](const Json& v, const std::string& key) {
    if (!v.is_number()) Fail("{}: '{}': must be a number", source, key);
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail("{}: '{}': must be finite", source, key);
    return x;
  };
  std::vector<double> u;
  for (size_t i = 0; i < knots.size(); ++i)
    u.push_back(number(knots[i], fmt::format("knots[{}]", i)));
  Points pts;
  for (size_t i = 0; i < points.size(); ++i) {
    const Json& p = points[i];
    if (!p.is_array() || p.size() != 3) {
      Fail("{}: 'control_points[{}]': must be an array [x, y, z]", source, i);
    }
    pts.emplace_back(number(p[0], fmt::format("control_points[{}][0]", i)),
                     number(p[1], fmt::format("control_points[{}][1]", i)),
                     number(p[2], fmt::format("control_points[{}][2]", i)));
  }
  std::vector<double> w;
  if (j.contains("weights") && !j["weights"].is_null()) {
    const Json& wj = j["weights"];
    if (!wj.is_array()) Fail("{}: 'weights': must be an array", source);
    for (size_t i = 0; i < wj.size(); ++i)
      w.push_back(number(wj[i], fmt::format("weights[{}]", i)));
  }
  try {
    return Curve(degree.get<int>(), std::move(u), std::move(pts), std::move(w));
  } catch (const Error& e) {
    Fail("{}: {}", source, e.what());
  }
}

Curve ReadCurveJson(const std::string& path) { return CurveFromJson(ReadJsonFile(path), path); }

void WriteCurveJson(const std::string& path, const Curve& curve) {
  WriteJsonFile(path, CurveToJson(curve));
}

}  // namespace pbdvr::nurbs
