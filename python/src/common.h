#pragma once
// Shared by the translation units of the pbdvr Python module: NumPy conversions with shape
// checks (a wrong shape is a pbdvr.Error naming the argument), the options bridge (a dict of
// "section.field" keys, the same keys as the CLI flags and TOML files) and the Bind functions
// of each area. No algorithm lives here: every binding calls the library stage the CLI calls.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::python {

namespace py = pybind11;

// ---- NumPy in: copies into the library's own types (they own their data), shape checked.
// `what` names the argument in error messages ("demos[3]", "q").
Eigen::MatrixXd ToMatrix(const py::handle& obj, std::string_view what, long cols = -1);
Eigen::VectorXd ToVector(const py::handle& obj, std::string_view what, long size = -1);
// Integers given as any numeric array; non-integral values are refused.
Eigen::MatrixXi ToIntMatrix(const py::handle& obj, std::string_view what, long cols = -1);
std::vector<Eigen::Vector3d> ToPoints(const py::handle& obj, std::string_view what);
std::vector<double> ToDoubles(const py::handle& obj, std::string_view what);
// A 4 x 4 homogeneous rigid transform.
Eigen::Isometry3d ToPose(const py::handle& obj, std::string_view what);
// A list (or tuple) of arrays.
std::vector<Eigen::MatrixXd> ToMatrixList(const py::handle& obj, std::string_view what,
                                          long cols = -1);

// ---- NumPy out: the result's buffer is moved into the array (no copy).
py::array Out(Eigen::MatrixXd&& m);
py::array Out(Eigen::VectorXd&& v);
py::array Out(std::vector<double>&& v);
py::array Out(std::vector<Eigen::Vector3d>&& points);  // (n, 3)
py::list OutList(std::vector<Eigen::MatrixXd>&& ms);   // a list of arrays
py::array OutInts(const std::vector<int>& v);          // int64 (small: copied)
py::array OutInts(const std::vector<int64_t>& v);
py::array OutInts(const Eigen::MatrixXi& m);       // int64 (rows, cols)
py::array OutPose(const Eigen::Isometry3d& pose);  // 4 x 4

// ---- Options. Applies {"section.field": value, ...} (CLI aliases such as "threshold" too)
// to `registry`; values may be bool, int, float or str. Unknown keys and bad values raise
// pbdvr.Error naming the key.
void ApplyOptions(OptionRegistry& registry, const py::handle& options);
// Raises pbdvr.UsageError when `why` is not empty (an Options::Check() result).
void RequireValid(const std::string& why);
// A choice given by name to a binding that takes it as an argument: the enumerator named
// `text` in `names`, else pbdvr.UsageError(`why`) (the message Check() gave for the text when
// the option was a string).
template <class Table>
auto ChoiceArg(const std::string& text, const Table& names, const std::string& why) {
  if (const auto value = FromName(text, names)) return *value;
  throw UsageError(why);
}
// The fields of a registry as a list of dicts (key, type, default, help, choices, aliases).
py::list DescribeRegistry(const OptionRegistry& registry);

// ---- Per-area bindings (one translation unit each, to keep rebuilds and CI time small).
void BindSession(py::module_& m);
void BindSignal(py::module_& m);
void BindTraj(py::module_& m);
void BindHmm(py::module_& m);
void BindNurbs(py::module_& m);
void BindRobot(py::module_& m);
void BindGraspStats(py::module_& m);

}  // namespace pbdvr::python

namespace pbdvr::python {

// One stage's Options resolved from a Python dict exactly as the CLI resolves its flags:
// defaults, then the given keys, then Check() (a failed check raises pbdvr.UsageError).
template <class Options, class... Section>
Options ResolveOptions(const py::handle& given, Section... section) {
  Options options;
  OptionRegistry registry;
  options.Describe(registry, section...);
  ApplyOptions(registry, given);
  return options;
}

// `pbdvr.options(stage)` lists the keys a stage accepts; each area registers its stages.
void AddStage(const std::string& name, py::list (*describe)());
py::list StageOptions(const std::string& name);
template <class Options, class... Section>
py::list DescribeStage(Section... section) {
  Options options;
  OptionRegistry registry;
  options.Describe(registry, section...);
  return DescribeRegistry(registry);
}

}  // namespace pbdvr::python
