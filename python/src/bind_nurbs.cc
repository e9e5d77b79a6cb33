// NURBS curves (thesis 4.3.3, appendix A): the Curve class (evaluation, derivatives, knot
// operations, local editing, JSON) and the fits of `pbdvr nurbs fit`.

#include <fmt/format.h>

#include "common.h"
#include "pbdvr/core/json.h"
#include "pbdvr/nurbs/curve_io.h"
#include "pbdvr/nurbs/demo_points.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/session/demos.h"

namespace pbdvr::python {
namespace {

using nurbs::Curve;

std::vector<nurbs::Points> ToDemoPoints(const py::handle& obj) {
  std::vector<nurbs::Points> out;
  if (py::isinstance<py::array>(obj)) {
    out.push_back(ToPoints(obj, "demos"));
    return out;
  }
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj)) {
    Fail("demos: expected an (n, 3) array or a list of them (or of pbdvr.Demonstration)");
  }
  size_t i = 0;
  for (const py::handle item : obj) {
    out.push_back(py::isinstance<session::Demonstration>(item)
                      ? item.cast<const session::Demonstration&>().position_m
                      : ToPoints(item, fmt::format("demos[{}]", i)));
    ++i;
  }
  if (out.empty()) Fail("demos: no demonstration");
  return out;
}

// C(u) (3,) for a scalar, (n, 3) for an array of parameters.
py::array CurveEvaluateBinding(const Curve& c, const py::object& u) {
  if (!py::isinstance<py::array>(u) && !py::isinstance<py::sequence>(u)) {
    Eigen::VectorXd p = c.Evaluate(py::cast<double>(u));
    return Out(std::move(p));
  }
  const std::vector<double> us = ToDoubles(u, "u");
  std::vector<Eigen::Vector3d> out(us.size());
  {
    py::gil_scoped_release release;
    for (size_t i = 0; i < us.size(); ++i) out[i] = c.Evaluate(us[i]);
  }
  return Out(std::move(out));
}

// (order + 1, 3) for a scalar, (n, order + 1, 3) for an array.
py::array DerivativesBinding(const Curve& c, const py::object& u, int order) {
  if (order < 0) throw UsageError(fmt::format("order must be >= 0, got {}", order));
  const bool scalar = !py::isinstance<py::array>(u) && !py::isinstance<py::sequence>(u);
  const std::vector<double> us =
      scalar ? std::vector<double>{py::cast<double>(u)} : ToDoubles(u, "u");
  std::vector<Eigen::Vector3d> out;
  out.reserve(us.size() * static_cast<size_t>(order + 1));
  {
    py::gil_scoped_release release;
    for (double x : us) {
      for (const auto& d : c.Derivatives(x, order)) out.push_back(d);
    }
  }
  py::array a = Out(std::move(out));
  if (scalar) return a;
  return a.attr("reshape")(static_cast<py::ssize_t>(us.size()), order + 1, 3);
}

Curve MakeCurve(int degree, const py::object& knots, const py::object& points,
                const py::object& weights) {
  return Curve(degree, ToDoubles(knots, "knots"), ToPoints(points, "control_points"),
               weights.is_none() ? std::vector<double>{} : ToDoubles(weights, "weights"));
}

py::dict FitDict(const nurbs::FitResult& r) {
  py::dict d;
  d["curve"] = py::cast(r.curve);
  d["params"] = Out(std::vector<double>(r.params));
  d["num_control_points"] = r.num_control_points;
  d["max_error_m"] = r.max_error_m;
  d["rms_error_m"] = r.rms_error_m;
  d["iterations"] = r.iterations;
  d["summary"] = r.summary();
  return d;
}

// `pbdvr nurbs fit` with the same option names and checks as its flags.
py::dict FitBinding(const py::object& demos, const std::string& method, int degree,
                    int control_points, double tolerance, const std::string& order,
                    const std::string& parameterization, int parameter_correction,
                    const std::string& knot_placement) {
  const bool lsq = method == "lsq";
  if (!lsq && method != "errbound") {
    throw UsageError(fmt::format("method must be lsq or errbound, got '{}'", method));
  }
  if (lsq && control_points <= 0) throw UsageError("method lsq needs control_points N");
  if (!lsq && !(tolerance > 0.0)) {
    throw UsageError(fmt::format("method errbound needs tolerance E > 0 (got {})", tolerance));
  }
  const auto in = ToDemoPoints(demos);
  nurbs::LeastSquaresOptions lo;
  lo.degree = degree;
  lo.num_control_points = control_points;
  lo.parameterization =
      ChoiceArg(parameterization, nurbs::kParameterizationNames,
                lsq ? "least-squares parameterization must be chord, centripetal or uniform"
                    : "error-bounded fit parameterization must be chord, centripetal or uniform");
  lo.parameter_correction_iterations = parameter_correction;
  if (lsq) {  // the error-bounded fit has no knot placement
    lo.knot_placement = ChoiceArg(knot_placement, nurbs::kKnotPlacementNames,
                                  "knot placement must be centered or piegl");
  }
  nurbs::ErrorBoundOptions eo;
  eo.degree = degree;
  eo.tolerance_m = tolerance;
  eo.parameterization = lo.parameterization;
  RequireValid(lsq ? lo.Check() : eo.Check());
  const nurbs::PointOrder point_order =
      ChoiceArg(order, nurbs::kPointOrderNames,
                fmt::format("unknown point order '{}' (distance or arclength)", order));
  nurbs::FitResult r;
  {
    py::gil_scoped_release release;
    const nurbs::OrderedPoints pts = nurbs::OrderDemonstrationPoints(in, point_order);
    r = lsq ? nurbs::FitLeastSquares(lo, pts.points, pts.params)
            : nurbs::FitWithinErrorBound(eo, pts.points, pts.params);
  }
  if (r.status != nurbs::FitStatus::kOk) Fail("{}", r.message);
  return FitDict(r);
}

void BindCurve(py::module_& m) {
  py::class_<Curve>(m, "Curve", "A NURBS curve in 3D (clamped knots; metres).")
      .def(py::init(&MakeCurve), py::arg("degree"), py::arg("knots"), py::arg("control_points"),
           py::arg("weights") = py::none(),
           "degree p, clamped knots (n + p + 2), control points (n + 1, 3), positive weights "
           "(None: all 1)")
      .def_property_readonly("degree", &Curve::degree)
      .def_property_readonly("knots",
                             [](const Curve& c) { return Out(std::vector<double>(c.knots())); })
      .def_property_readonly(
          "control_points",
          [](const Curve& c) { return Out(std::vector<Eigen::Vector3d>(c.control_points())); },
          "(n + 1, 3) copy")
      .def_property_readonly("weights",
                             [](const Curve& c) { return Out(std::vector<double>(c.weights())); })
      .def_property_readonly("num_control_points", &Curve::num_control_points)
      .def_property_readonly("is_rational", &Curve::is_rational)
      .def_property_readonly("domain",
                             [](const Curve& c) { return py::make_tuple(c.u_min(), c.u_max()); })
      .def("evaluate", &CurveEvaluateBinding, py::arg("u"),
           "C(u): (3,) for a scalar u, (n, 3) for an array (u clamped to the domain)")
      .def("__call__", &CurveEvaluateBinding, py::arg("u"))
      .def("derivatives", &DerivativesBinding, py::arg("u"), py::arg("order"),
           "C, C', ..., C^(order) w.r.t. u: (order + 1, 3), or (n, order + 1, 3) for an array")
      .def("curvature", &Curve::Curvature, py::arg("u"), "|C' x C''| / |C'|^3 (1/m)")
      .def("length", &Curve::Length, "arc length (m)")
      .def("arc_length", &Curve::ArcLength, py::arg("u0"), py::arg("u1"))
      .def("max_curvature", &Curve::MaxCurvature)
      .def("bending_energy", &Curve::BendingEnergy, "integral of curvature^2 ds (1/m)")
      .def(
          "equal_arc_length_parameters",
          [](const Curve& c, int count) { return Out(c.EqualArcLengthParameters(count)); },
          py::arg("count"))
      .def(
          "closest_parameter",
          [](const Curve& c, const py::object& q) {
            double dist = 0;
            const double u = c.ClosestParameter(ToVector(q, "q", 3), &dist);
            return py::make_tuple(u, dist);
          },
          py::arg("q"), "(u, distance) of the closest point to q")
      .def("influence_interval", &Curve::InfluenceInterval, py::arg("index"),
           "[u_i, u_(i+p+1)]: outside it control point i has no influence")
      .def(
          "move_control_point",
          [](Curve& c, int index, const py::object& delta) {
            c.MoveControlPoint(index, ToVector(delta, "delta", 3));
          },
          py::arg("index"), py::arg("delta"),
          "moves control point index by delta (m), in place (`pbdvr nurbs edit --move`)")
      .def("insert_knot", &Curve::InsertKnot, py::arg("u"), py::arg("times") = 1)
      .def(
          "remove_knot",
          [](const Curve& c, double u, int times, double tolerance) {
            int removed = 0;
            Curve r = c.RemoveKnot(u, times, tolerance, &removed);
            return py::make_tuple(r, removed);
          },
          py::arg("u"), py::arg("times"), py::arg("tolerance"), "(curve, times removed)")
      .def("elevate_degree", &Curve::ElevateDegree, py::arg("times") = 1)
      .def("reversed", &Curve::Reversed)
      .def(
          "transformed",
          [](const Curve& c, const py::object& a_from_b) {
            return c.Transformed(ToPose(a_from_b, "a_from_b"));
          },
          py::arg("a_from_b"), "the curve mapped through a 4 x 4 rigid transform")
      .def("copy", [](const Curve& c) { return Curve(c); })
      .def(
          "to_json", [](const Curve& c) { return nurbs::CurveToJson(c).dump(2) + "\n"; },
          "the curve JSON text")
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& source) {
            Json j;
            try {
              j = Json::parse(text);
            } catch (const std::exception& e) {
              Fail("{}: not valid JSON ({})", source, e.what());
            }
            return nurbs::CurveFromJson(j, source);
          },
          py::arg("text"), py::arg("source") = "json")
      .def_static("read", &nurbs::ReadCurveJson, py::arg("path"))
      .def(
          "write", [](const Curve& c, const std::string& p) { nurbs::WriteCurveJson(p, c); },
          py::arg("path"), "writes the curve JSON atomically")
      .def("__repr__", [](const Curve& c) {
        return fmt::format("<pbdvr.Curve degree {} with {} control points>", c.degree(),
                           c.num_control_points());
      });
}

}  // namespace

void BindNurbs(py::module_& m) {
  BindCurve(m);
  m.def("nurbs_fit", &FitBinding, py::arg("demos"), py::arg("method") = "lsq",
        py::arg("degree") = 3, py::arg("control_points") = 0, py::arg("tolerance") = 0.0,
        py::arg("order") = "distance", py::arg("parameterization") = "chord",
        py::arg("parameter_correction") = 0, py::arg("knot_placement") = "centered",
        "`pbdvr nurbs fit`: one curve through the points of one or several demonstrations "
        "((n, 3) arrays or Demonstrations). method 'lsq' (eq. 4.9, control_points) or "
        "'errbound' (tolerance in m); order 'distance' (thesis) or 'arclength'. Returns curve, "
        "params, num_control_points, max_error_m, rms_error_m, iterations, summary.");
  m.def(
      "nurbs_interpolate",
      [](const py::object& points, int degree, const std::string& parameterization,
         const py::object& start_tangent, const py::object& end_tangent) {
        nurbs::InterpolationOptions o;
        o.degree = degree;
        o.parameterization =
            ChoiceArg(parameterization, nurbs::kParameterizationNames,
                      "interpolation parameterization must be chord or centripetal");
        if (!start_tangent.is_none() || !end_tangent.is_none()) {
          if (start_tangent.is_none() || end_tangent.is_none()) {
            throw UsageError("give both start_tangent and end_tangent, or neither");
          }
          o.use_end_tangents = true;
          o.start_tangent = ToVector(start_tangent, "start_tangent", 3);
          o.end_tangent = ToVector(end_tangent, "end_tangent", 3);
        }
        RequireValid(o.Check());
        return nurbs::Interpolate(o, ToPoints(points, "points"));
      },
      py::arg("points"), py::arg("degree") = 3, py::arg("parameterization") = "chord",
      py::arg("start_tangent") = py::none(), py::arg("end_tangent") = py::none(),
      "Global interpolation through (n, 3) points (P&T 9.2.1/9.2.2).");
  m.def(
      "nurbs_deviation",
      [](const Curve& c, const py::object& points) {
        const auto d = nurbs::MeasureDeviation(c, ToPoints(points, "points"));
        return py::dict(py::arg("max_m") = d.max_m, py::arg("rms_m") = d.rms_m,
                        py::arg("worst_index") = d.worst_index);
      },
      py::arg("curve"), py::arg("points"),
      "Distances of points to the curve (closest-point projection): max_m, rms_m, worst_index.");
}

}  // namespace pbdvr::python
