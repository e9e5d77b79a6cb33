#include "pbdvr/session/array_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include <fmt/format.h>
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/core/plugin.h"
#include "pbdvr/session/arrays_plugin_api.h"

namespace pbdvr::session {
namespace {

// A numeric array of any rank, values widened to double. Column-major (MATLAB, NumPy's
// fortran_order) or row-major (NumPy's default C order).
struct NumArray {
  std::string where;  // "FILE: variable 'x'" for messages
  std::vector<size_t> dims;
  std::vector<double> data;
  bool column_major = true;

  double At(size_t i, size_t j) const {  // 2-D
    return column_major ? data[i + j * dims[0]] : data[i * dims[1] + j];
  }
  double At(size_t i, size_t j, size_t k) const {  // 3-D
    return column_major ? data[i + dims[0] * (j + dims[1] * k)]
                        : data[(i * dims[1] + j) * dims[2] + k];
  }
};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Extension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  return Lower(path.substr(dot));
}

// ---- columns and orientation ----------------------------------------------------------------

std::vector<char> ParseColumns(const std::string& spec) {
  std::vector<char> roles;
  size_t start = 0;
  while (start <= spec.size()) {
    size_t end = spec.find(',', start);
    if (end == std::string::npos) end = spec.size();
    std::string name = spec.substr(start, end - start);
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    if (name != "t" && name != "x" && name != "y" && name != "z" && name != "-") {
      throw Error(
          fmt::format("columns: '{}' is not one of t, x, y, z or - (skip) in '{}'", name, spec));
    }
    if (name != "-" && std::count(roles.begin(), roles.end(), name[0]) > 0) {
      throw Error(fmt::format("columns: '{}' appears twice in '{}'", name, spec));
    }
    roles.push_back(name[0]);
    start = end + 1;
  }
  if (std::count(roles.begin(), roles.end(), 'x') == 0 ||
      std::count(roles.begin(), roles.end(), 'y') == 0) {
    throw Error(fmt::format("columns '{}' must name x and y", spec));
  }
  return roles;
}

// Roles for D values per sample; an empty vector when "auto" cannot name D values.
std::vector<char> RolesFor(const ArrayImportOptions& o, size_t d) {
  if (o.columns != "auto") {
    auto roles = ParseColumns(o.columns);
    return roles.size() == d ? roles : std::vector<char>{};
  }
  if (d == 3) return {'x', 'y', 'z'};
  if (d == 4) return {'t', 'x', 'y', 'z'};
  return {};
}

std::string ColumnsHint(const ArrayImportOptions& o) {
  return o.columns == "auto" ? "3 (x,y,z) or 4 (t,x,y,z) values per sample, or give --columns"
                             : fmt::format("{} values per sample (--columns {})",
                                           ParseColumns(o.columns).size(), o.columns);
}

enum class Side { kUnknown, kSamplesByDims, kDimsBySamples };

Side GuessSide(const NumArray& a, const ArrayImportOptions& o) {
  if (o.orientation == ArrayOrientation::kSamplesByDims) return Side::kSamplesByDims;
  if (o.orientation == ArrayOrientation::kDimsBySamples) return Side::kDimsBySamples;
  const bool cols_fit = !RolesFor(o, a.dims[1]).empty();
  const bool rows_fit = !RolesFor(o, a.dims[0]).empty();
  if (cols_fit && !rows_fit) return Side::kSamplesByDims;
  if (rows_fit && !cols_fit) return Side::kDimsBySamples;
  return Side::kUnknown;
}

// ---- arrays to demonstrations ---------------------------------------------------------------

// One demo from samples x values accessor get(n, v).
template <class Get>
Demonstration MakeDemo(const std::string& where, int index, size_t samples, size_t values,
                       const Get& get, const ArrayImportOptions& o) {
  const std::vector<char> roles = RolesFor(o, values);
  if (roles.empty())
    Fail("{}: demo {} has {} values per sample; expected {}", where, index, values, ColumnsHint(o));
  size_t n_used = samples;  // trailing all-NaN samples are padding
  while (n_used > 0) {
    bool all_nan = true;
    for (size_t v = 0; v < values && all_nan; ++v) all_nan = std::isnan(get(n_used - 1, v));
    if (!all_nan) break;
    --n_used;
  }
  if (n_used == 0) Fail("{}: demo {} has no samples", where, index);
  const double scale = MetresPerUnit(o.units);
  Demonstration d;
  d.index = index;
  for (size_t n = 0; n < n_used; ++n) {
    double t = static_cast<double>(n) / o.rate_hz;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (size_t v = 0; v < values; ++v) {
      const double value = get(n, v);
      if (roles[v] == '-') continue;
      if (!std::isfinite(value)) {
        Fail("{}: demo {} sample {}: value {} ({}) is not a finite number", where, index, n + 1,
             v + 1, roles[v]);
      }
      if (roles[v] == 't') t = value;
      if (roles[v] == 'x') p.x() = value * scale;
      if (roles[v] == 'y') p.y() = value * scale;
      if (roles[v] == 'z') p.z() = value * scale;
    }
    if (!d.t_s.empty() && !(t > d.t_s.back())) {
      Fail("{}: demo {} sample {}: time {} does not increase (previous {})", where, index, n + 1, t,
           d.t_s.back());
    }
    d.t_s.push_back(t);
    d.position_m.push_back(p);
  }
  return d;
}

Demonstration DemoFromMatrix(const NumArray& a, Side side, int index, const ArrayImportOptions& o) {
  if (side == Side::kSamplesByDims) {
    return MakeDemo(
        a.where, index, a.dims[0], a.dims[1], [&](size_t n, size_t v) { return a.At(n, v); }, o);
  }
  return MakeDemo(
      a.where, index, a.dims[1], a.dims[0], [&](size_t n, size_t v) { return a.At(v, n); }, o);
}

std::vector<Demonstration> DemosFrom3D(const NumArray& a, const ArrayImportOptions& o) {
  std::vector<Demonstration> demos;
  for (size_t k = 0; k < a.dims[0]; ++k) {
    demos.push_back(MakeDemo(
        a.where, static_cast<int>(k + 1), a.dims[1], a.dims[2],
        [&](size_t n, size_t v) { return a.At(k, n, v); }, o));
  }
  if (demos.empty()) Fail("{}: the 3-D array holds no demo (first dimension 0)", a.where);
  return demos;
}

// Matrices, one per demo. Orientation: as asked, else each matrix's own guess, and the
// matrices whose shape cannot tell (e.g. 3 x 3) follow the others.
std::vector<Demonstration> DemosFromMatrices(const std::vector<NumArray>& list,
                                             const ArrayImportOptions& o) {
  std::vector<Side> sides;
  Side agreed = Side::kUnknown;
  for (const NumArray& a : list) {
    if (a.dims.size() != 2) {
      Fail("{}: demo {} is a {}-D array; each demo must be a 2-D matrix", a.where, sides.size() + 1,
           a.dims.size());
    }
    sides.push_back(GuessSide(a, o));
    if (sides.back() == Side::kUnknown) continue;
    if (agreed != Side::kUnknown && agreed != sides.back()) {
      Fail("{}: demo {} is {} x {} but earlier demos lie the other way: give --orientation",
           a.where, sides.size(), a.dims[0], a.dims[1]);
    }
    agreed = sides.back();
  }
  std::vector<Demonstration> demos;
  for (size_t i = 0; i < list.size(); ++i) {
    Side s = sides[i] == Side::kUnknown ? agreed : sides[i];
    if (s == Side::kUnknown) {
      Fail(
          "{}: cannot tell samples from values in a {} x {} matrix (expected {}): give "
          "--orientation samples-by-dims or dims-by-samples",
          list[i].where, list[i].dims[0], list[i].dims[1], ColumnsHint(o));
    }
    demos.push_back(DemoFromMatrix(list[i], s, static_cast<int>(i + 1), o));
  }
  return demos;
}

// ---- MATLAB (libmatio, in the arrays plugin) -----------------------------------------------

const ArraysApi& Arrays() { return Plugin<ArraysApi>(); }

NumArray FromMatValue(const MatValue& v, const std::string& where) {
  NumArray a;
  a.where = where;
  a.column_major = true;
  a.dims = v.dims;
  size_t n = 1;
  for (size_t d : a.dims) n *= d;
  if (v.is_complex) Fail("{}: complex numbers are not positions", where);
  if (v.is_logical) Fail("{}: holds text, logical or sparse data, not a numeric matrix", where);
  if (n == 0) return a;
  if (v.data_missing) Fail("{}: no data could be read", where);
  if (v.bad_data_type >= 0) {
    Fail("{}: not a numeric matrix (matio data type {})", where, v.bad_data_type);
  }
  a.data = v.data;
  return a;
}

size_t NumElements(const MatValue& v) {
  size_t n = 1;
  for (size_t d : v.dims) n *= d;
  return n;
}

// The field holding each demo: o.field, else the only numeric one (judged on element 1).
size_t StructField(const MatValue& v, const ArrayImportOptions& o, const std::string& where) {
  std::vector<std::string> numeric;
  for (size_t f = 0; f < v.fields.size(); ++f) {
    if (f < v.items.size() && v.items[f].kind == MatValue::kNumeric) numeric.push_back(v.fields[f]);
  }
  const std::string field = o.field.empty() && numeric.size() == 1 ? numeric.front() : o.field;
  if (!o.field.empty() && std::find(v.fields.begin(), v.fields.end(), o.field) == v.fields.end()) {
    Fail("{}: struct has no field '{}' (fields: {})", where, o.field, fmt::join(v.fields, ", "));
  }
  if (o.field.empty() && numeric.size() != 1) {
    Fail("{}: struct fields {}: {} numeric; give --field NAME", where, fmt::join(v.fields, ", "),
         numeric.size());
  }
  return static_cast<size_t>(std::find(v.fields.begin(), v.fields.end(), field) - v.fields.begin());
}

std::vector<Demonstration> DemosFromMatValue(const MatValue& v, const std::string& where,
                                             const ArrayImportOptions& o) {
  std::vector<NumArray> list;
  if (v.kind == MatValue::kCell) {
    for (size_t i = 0; i < v.items.size(); ++i) {
      if (v.items[i].kind != MatValue::kNumeric) {
        Fail("{}: cell {} is not a numeric matrix", where, i + 1);
      }
      list.push_back(FromMatValue(v.items[i], fmt::format("{}{{{}}}", where, i + 1)));
    }
  } else if (v.kind == MatValue::kStruct) {
    const size_t f = StructField(v, o, where), nfields = v.fields.size();
    for (size_t i = 0; i < NumElements(v); ++i) {
      const MatValue& item = v.items[i * nfields + f];
      const std::string w = fmt::format("{}({}).{}", where, i + 1, v.fields[f]);
      if (item.kind != MatValue::kNumeric) Fail("{}: not a numeric matrix", w);
      list.push_back(FromMatValue(item, w));
    }
  } else if (v.kind == MatValue::kNumeric) {
    NumArray a = FromMatValue(v, where);
    if (a.dims.size() == 3) return DemosFrom3D(a, o);
    list.push_back(std::move(a));
  } else {
    Fail("{}: expected a cell array, a struct array or a numeric array", where);
  }
  if (list.empty()) Fail("{}: holds no demo", where);
  return DemosFromMatrices(list, o);
}

std::vector<Demonstration> ReadMat(const std::string& path, const ArrayImportOptions& o) {
  std::vector<std::string> names;
  if (!Arrays().mat_variables(path, &names)) {
    Fail("{}: not a MATLAB file that libmatio can read (v4, v5/v7 or v7.3)", path);
  }
  std::string name = o.variable;
  if (name.empty()) {
    if (names.size() != 1) {
      Fail("{}: {} variables ({}): give --variable NAME", path, names.size(),
           fmt::join(names, ", "));
    }
    name = names.front();
  } else if (std::find(names.begin(), names.end(), name) == names.end()) {
    Fail("{}: no variable '{}' (variables: {})", path, name, fmt::join(names, ", "));
  }
  MatValue v;
  if (!Arrays().mat_read(path, name, &v)) Fail("{}: variable '{}' could not be read", path, name);
  return DemosFromMatValue(v, fmt::format("{}: variable '{}'", path, name), o);
}

// ---- NumPy .npy / .npz ----------------------------------------------------------------------

// The value of `key` in the .npy header dict, as text up to the next top-level comma.
std::string HeaderValue(const std::string& header, const std::string& key,
                        const std::string& where) {
  const size_t k = header.find("'" + key + "'");
  if (k == std::string::npos) Fail("{}: .npy header has no '{}'", where, key);
  size_t p = header.find(':', k);
  if (p == std::string::npos) Fail("{}: .npy header is malformed", where);
  ++p;
  while (p < header.size() && header[p] == ' ') ++p;
  size_t e = p;
  if (header[p] == '(') {
    e = header.find(')', p);
    if (e == std::string::npos) Fail("{}: .npy header is malformed", where);
    return header.substr(p, e - p + 1);
  }
  while (e < header.size() && header[e] != ',' && header[e] != '}') ++e;
  std::string v = header.substr(p, e - p);
  v.erase(v.find_last_not_of(" ") + 1);
  return v;
}

template <class T>
void WidenSwapped(const char* src, size_t n, bool swap, std::vector<double>& out) {
  out.resize(n);
  for (size_t i = 0; i < n; ++i) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, src + i * sizeof(T), sizeof(T));
    if (swap) std::reverse(bytes, bytes + sizeof(T));
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    out[i] = static_cast<double>(value);
  }
}

NumArray ParseNpy(const std::string& bytes, const std::string& where) {
  static const std::string kMagic = "\x93NUMPY";
  if (bytes.size() < 10 || bytes.compare(0, 6, kMagic) != 0) Fail("{}: not a .npy array", where);
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) |
                 (static_cast<size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) Fail("{}: truncated .npy header", where);
    for (int i = 0; i < 4; ++i)
      header_len |= static_cast<size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    offset = 12;
  } else {
    Fail("{}: .npy format version {} is not known", where, major);
  }
  if (offset + header_len > bytes.size()) Fail("{}: truncated .npy header", where);
  const std::string header = bytes.substr(offset, header_len);
  std::string descr = HeaderValue(header, "descr", where);
  if (descr.size() < 3 || descr.front() != '\'' || descr.back() != '\'') {
    Fail("{}: .npy dtype {} is not a plain numeric type (structured arrays are not read)", where,
         descr);
  }
  descr = descr.substr(1, descr.size() - 2);
  NumArray a;
  a.where = where;
  a.column_major = HeaderValue(header, "fortran_order", where) == "True";
  const std::string shape = HeaderValue(header, "shape", where);
  for (size_t p = 1; p < shape.size();) {
    while (p < shape.size() && !std::isdigit(static_cast<unsigned char>(shape[p]))) ++p;
    if (p >= shape.size()) break;
    size_t e = p;
    while (e < shape.size() && std::isdigit(static_cast<unsigned char>(shape[e]))) ++e;
    a.dims.push_back(std::stoull(shape.substr(p, e - p)));
    p = e;
  }
  const char order = descr[0];
  const char kind = descr[1];
  const int size = std::atoi(descr.c_str() + 2);
  if (kind == 'O') {
    Fail(
        "{}: an object array (pickled, e.g. a list of demos of unequal length): save each demo "
        "as its own array with np.savez, or pad a 3-D array with NaN",
        where);
  }
  const bool little = order == '<' || order == '|' || order == '=';
  const bool swap = !little;  // this reader runs on little-endian machines (x86-64, arm64)
  size_t n = 1;
  for (size_t d : a.dims) n *= d;
  const char* data = bytes.data() + offset + header_len;
  const size_t available = bytes.size() - offset - header_len;
  if (size <= 0 || n > available / static_cast<size_t>(size)) {
    Fail("{}: .npy data is truncated ({} values of {} bytes expected)", where, n, size);
  }
  if (kind == 'f' && size == 8)
    WidenSwapped<double>(data, n, swap, a.data);
  else if (kind == 'f' && size == 4)
    WidenSwapped<float>(data, n, swap, a.data);
  else if (kind == 'i' && size == 1)
    WidenSwapped<int8_t>(data, n, swap, a.data);
  else if (kind == 'i' && size == 2)
    WidenSwapped<int16_t>(data, n, swap, a.data);
  else if (kind == 'i' && size == 4)
    WidenSwapped<int32_t>(data, n, swap, a.data);
  else if (kind == 'i' && size == 8)
    WidenSwapped<int64_t>(data, n, swap, a.data);
  else if (kind == 'u' && size == 1)
    WidenSwapped<uint8_t>(data, n, swap, a.data);
  else if (kind == 'u' && size == 2)
    WidenSwapped<uint16_t>(data, n, swap, a.data);
  else if (kind == 'u' && size == 4)
    WidenSwapped<uint32_t>(data, n, swap, a.data);
  else if (kind == 'u' && size == 8)
    WidenSwapped<uint64_t>(data, n, swap, a.data);
  else
    Fail("{}: .npy dtype '{}' is not a real number type (float, int, uint)", where, descr);
  return a;
}

std::string ReadBinary(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail("{}: cannot open", path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<Demonstration> DemosFromArrays(std::vector<NumArray> arrays, const std::string& path,
                                           const ArrayImportOptions& o) {
  if (arrays.empty()) Fail("{}: holds no array", path);
  if (arrays.size() == 1 && arrays[0].dims.size() == 3) return DemosFrom3D(arrays[0], o);
  for (const NumArray& a : arrays) {
    if (a.dims.size() == 3) {
      Fail("{}: a 3-D array beside others: give --variable NAME to choose one", a.where);
    }
  }
  return DemosFromMatrices(arrays, o);
}

std::vector<Demonstration> ReadNpz(const std::string& path, const ArrayImportOptions& o) {
  std::vector<NpzMember> members;
  int error = 0;
  if (!Arrays().npz_members(path, o.variable, &members, &error)) {
    Fail("{}: not a NumPy .npz archive (zip error {})", path, error);
  }
  std::vector<NumArray> arrays;
  std::vector<std::string> names;
  for (const NpzMember& m : members) {
    names.push_back(m.name);
    if (m.status == NpzMember::kSkipped) continue;
    if (m.status == NpzMember::kUnreadable) {
      Fail("{}: cannot read archive member '{}'", path, m.name);
    }
    if (m.status == NpzMember::kDamaged) Fail("{}: archive member '{}' is damaged", path, m.name);
    arrays.push_back(ParseNpy(m.bytes, fmt::format("{}: array '{}'", path, m.name)));
  }
  if (!o.variable.empty() && arrays.empty()) {
    Fail("{}: no array '{}' (arrays: {})", path, o.variable, fmt::join(names, ", "));
  }
  return DemosFromArrays(std::move(arrays), path, o);
}

}  // namespace

std::string ArrayImportOptions::Check() const {
  if (MetresPerUnit(units) == 0.0) {
    return "units must be m, cm, mm or in, not " + std::to_string(static_cast<int>(units));
  }
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) return "rate must be a positive number of Hz";
  if (ToString(orientation).empty()) {
    return "orientation must be auto, samples-by-dims or dims-by-samples";
  }
  if (columns != "auto") {
    try {
      ParseColumns(columns);
    } catch (const Error& e) {
      return e.what();
    }
  }
  return {};
}

void ArrayImportOptions::Describe(OptionRegistry& r, std::string_view s) {
  r.Add(s, "variable", &variable,
        ".mat variable or .npz array to read (empty: all / the only one)");
  r.Add(s, "field", &field, "struct arrays: the field holding each demo (empty: the only numeric)");
  r.Add(s, "columns", &columns, "values of a sample in order: auto, or e.g. t,x,y,z or x,y,z,-,-");
  r.AddEnum(s, "orientation", &orientation, kArrayOrientationNames,
            "2-D matrices: N x D (samples-by-dims) or D x N; auto guesses from the shape");
  r.AddEnum(s, "units", &units, kLengthUnitNames, "units of x, y, z in the file");
  // rate_hz is set from the import command's --rate-hz, shared with CSV input.
}

bool IsArrayFile(const std::string& path) {
  const std::string ext = Extension(path);
  return ext == ".mat" || ext == ".npy" || ext == ".npz";
}

std::vector<Demonstration> ReadArrayDemonstrations(const std::string& path,
                                                   const ArrayImportOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw Error(why);
  const std::string ext = Extension(path);
  std::vector<Demonstration> demos;
  if (ext == ".mat") {
    demos = ReadMat(path, options);
  } else if (ext == ".npy") {
    std::vector<NumArray> one;
    one.push_back(ParseNpy(ReadBinary(path), path));
    demos = DemosFromArrays(std::move(one), path, options);
  } else if (ext == ".npz") {
    demos = ReadNpz(path, options);
  } else {
    Fail("{}: not a .mat, .npy or .npz file", path);
  }
  for (auto& d : demos) d.source = path;
  return demos;
}

}  // namespace pbdvr::session
