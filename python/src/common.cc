#include "common.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

namespace pbdvr::python {
namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string ShapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

Doubles AsDoubles(const py::handle& obj, std::string_view what) {
  Doubles a = Doubles::ensure(obj);  // converts lists and other dtypes; null when it cannot
  if (!a) Fail("{}: expected an array of numbers", what);
  return a;
}

// Capsule owning a heap object: the array's buffer stays valid as long as the array lives.
template <class T>
py::capsule Owner(T* p) {
  return py::capsule(p, [](void* q) { delete static_cast<T*>(q); });
}

std::map<std::string, py::list (*)()>& Stages() {
  static std::map<std::string, py::list (*)()> stages;
  return stages;
}

}  // namespace

Eigen::MatrixXd ToMatrix(const py::handle& obj, std::string_view what, long cols) {
  if (obj.is_none()) Fail("{}: expected an array, got None", what);
  const Doubles a = AsDoubles(obj, what);
  if (a.ndim() != 2 || (cols >= 0 && a.shape(1) != cols)) {
    Fail("{}: expected a 2-D array of shape (n, {}), got shape {}", what,
         cols >= 0 ? std::to_string(cols) : "k", ShapeText(a));
  }
  Eigen::MatrixXd m(a.shape(0), a.shape(1));
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    for (py::ssize_t j = 0; j < a.shape(1); ++j) m(i, j) = r(i, j);
  }
  return m;
}

Eigen::VectorXd ToVector(const py::handle& obj, std::string_view what, long size) {
  if (obj.is_none()) Fail("{}: expected an array, got None", what);
  const Doubles a = AsDoubles(obj, what);
  if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size)) {
    Fail("{}: expected a 1-D array of {} values, got shape {}", what,
         size >= 0 ? std::to_string(size) : "n", ShapeText(a));
  }
  Eigen::VectorXd v(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) v[i] = a.at(i);
  return v;
}

Eigen::MatrixXi ToIntMatrix(const py::handle& obj, std::string_view what, long cols) {
  const Eigen::MatrixXd m = ToMatrix(obj, what, cols);
  Eigen::MatrixXi out(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      const double v = m(i, j);
      if (!std::isfinite(v) || v != std::round(v) || std::abs(v) > 2e9) {
        Fail("{}: row {} column {}: {} is not an integer symbol", what, i, j, v);
      }
      out(i, j) = static_cast<int>(v);
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> ToPoints(const py::handle& obj, std::string_view what) {
  const Eigen::MatrixXd m = ToMatrix(obj, what, 3);
  std::vector<Eigen::Vector3d> out(static_cast<size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) out[static_cast<size_t>(i)] = m.row(i).transpose();
  return out;
}

std::vector<double> ToDoubles(const py::handle& obj, std::string_view what) {
  const Eigen::VectorXd v = ToVector(obj, what);
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::Isometry3d ToPose(const py::handle& obj, std::string_view what) {
  if (obj.is_none()) Fail("{}: expected a 4 x 4 transform, got None", what);
  const Doubles a = AsDoubles(obj, what);
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
    Fail("{}: expected a 4 x 4 homogeneous transform, got shape {}", what, ShapeText(a));
  }
  Eigen::Matrix4d m;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) m(i, j) = a.at(i, j);
  }
  if (!m.allFinite() || !m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-12)) {
    Fail("{}: not a homogeneous transform (last row must be 0 0 0 1, values finite)", what);
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || r.determinant() < 0) {
    Fail("{}: the upper-left 3 x 3 block is not a rotation", what);
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.matrix() = m;
  return pose;
}

std::vector<Eigen::MatrixXd> ToMatrixList(const py::handle& obj, std::string_view what, long cols) {
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj)) {
    Fail("{}: expected a list of arrays", what);
  }
  std::vector<Eigen::MatrixXd> out;
  size_t i = 0;
  for (const py::handle item : obj) {
    out.push_back(ToMatrix(item, fmt::format("{}[{}]", what, i++), cols));
  }
  return out;
}

py::array Out(Eigen::MatrixXd&& m) {
  auto* p = new Eigen::MatrixXd(std::move(m));
  const py::ssize_t r = p->rows(), c = p->cols(), s = sizeof(double);
  return py::array_t<double>({r, c}, {s, s * r}, p->data(), Owner(p));  // column-major
}

py::array Out(Eigen::VectorXd&& v) {
  auto* p = new Eigen::VectorXd(std::move(v));
  return py::array_t<double>({static_cast<py::ssize_t>(p->size())}, {sizeof(double)}, p->data(),
                             Owner(p));
}

py::array Out(std::vector<double>&& v) {
  auto* p = new std::vector<double>(std::move(v));
  return py::array_t<double>({static_cast<py::ssize_t>(p->size())}, {sizeof(double)}, p->data(),
                             Owner(p));
}

py::array Out(std::vector<Eigen::Vector3d>&& points) {
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "packed 3-vectors");
  auto* p = new std::vector<Eigen::Vector3d>(std::move(points));
  const py::ssize_t n = static_cast<py::ssize_t>(p->size()), s = sizeof(double);
  return py::array_t<double>({n, py::ssize_t{3}}, {3 * s, s},
                             p->empty() ? nullptr : p->front().data(), Owner(p));
}

py::list OutList(std::vector<Eigen::MatrixXd>&& ms) {
  py::list out;
  for (auto& m : ms) out.append(Out(std::move(m)));
  return out;
}

py::array OutInts(const std::vector<int>& v) {
  py::array_t<int64_t> a(static_cast<py::ssize_t>(v.size()));
  auto w = a.mutable_unchecked<1>();
  for (size_t i = 0; i < v.size(); ++i) w(static_cast<py::ssize_t>(i)) = v[i];
  return a;
}

py::array OutInts(const std::vector<int64_t>& v) {
  py::array_t<int64_t> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array OutInts(const Eigen::MatrixXi& m) {
  py::array_t<int64_t> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) w(i, j) = m(i, j);
  }
  return a;
}

py::array OutPose(const Eigen::Isometry3d& pose) {
  Eigen::MatrixXd m = pose.matrix();
  return Out(std::move(m));
}

void ApplyOptions(OptionRegistry& registry, const py::handle& options) {
  if (options.is_none()) return;
  if (!py::isinstance<py::dict>(options)) {
    Fail("options: expected a dict of \"section.field\": value (see pbdvr.options(stage))");
  }
  for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(options)) {
    if (!py::isinstance<py::str>(k)) Fail("options: keys must be strings");
    std::string key = py::cast<std::string>(k);
    for (const auto& f : registry.fields()) {
      for (const auto& a : f.aliases) {
        if (a == key) key = f.key;
      }
    }
    std::string text;
    if (py::isinstance<py::bool_>(v)) {
      text = py::cast<bool>(v) ? "true" : "false";
    } else if (py::isinstance<py::int_>(v) || py::isinstance<py::str>(v)) {
      text = py::cast<std::string>(py::str(v));
    } else if (py::hasattr(v, "__index__")) {  // NumPy integers
      text = py::cast<std::string>(py::str(py::int_(py::reinterpret_borrow<py::object>(v))));
    } else if (py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")) {
      text = py::cast<std::string>(py::repr(py::float_(py::reinterpret_borrow<py::object>(v))));
    } else {
      Fail("options: '{}': expected a bool, int, float or str", key);
    }
    registry.Set(key, text, "options");
  }
}

void RequireValid(const std::string& why) {
  if (!why.empty()) throw UsageError(why);
}

py::list DescribeRegistry(const OptionRegistry& registry) {
  py::list out;
  for (const auto& f : registry.fields()) {
    py::dict d;
    d["key"] = f.key;
    d["type"] = f.type;
    d["default"] = f.default_text;
    d["help"] = f.help;
    d["choices"] = f.choices;
    d["aliases"] = f.aliases;
    out.append(d);
  }
  return out;
}

void AddStage(const std::string& name, py::list (*describe)()) { Stages()[name] = describe; }

py::list StageOptions(const std::string& name) {
  const auto it = Stages().find(name);
  if (it == Stages().end()) {
    std::string known;
    for (const auto& [n, f] : Stages()) known += (known.empty() ? "" : ", ") + n;
    throw UsageError(fmt::format("unknown stage '{}' (known: {})", name, known));
  }
  return it->second();
}

}  // namespace pbdvr::python
