// libpbdvr_arrays.so (pbdvr/session/arrays_plugin_api.h): MATLAB files through libmatio, .npz
// archives through libzip, for array_import.cc.

#include <cstdint>
#include <memory>

#include <matio.h>
#include <zip.h>

#include "pbdvr/core/plugin.h"
#include "pbdvr/session/arrays_plugin_api.h"

namespace pbdvr::session {
namespace {

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatPtr = std::unique_ptr<mat_t, MatCloser>;
using VarPtr = std::unique_ptr<matvar_t, VarFreer>;

template <class T>
void Widen(const void* src, size_t n, std::vector<double>& out) {
  const T* p = static_cast<const T*>(src);
  out.resize(n);
  for (size_t i = 0; i < n; ++i) out[i] = static_cast<double>(p[i]);
}

bool IsNumericClass(matio_classes c) {
  return c == MAT_C_DOUBLE || c == MAT_C_SINGLE || c == MAT_C_INT8 || c == MAT_C_UINT8 ||
         c == MAT_C_INT16 || c == MAT_C_UINT16 || c == MAT_C_INT32 || c == MAT_C_UINT32 ||
         c == MAT_C_INT64 || c == MAT_C_UINT64;
}

void WidenData(const matvar_t* v, size_t n, MatValue* out) {
  if (n == 0 || v->isComplex || v->isLogical) return;  // the reader refuses these first
  if (v->data == nullptr) {
    out->data_missing = true;
    return;
  }
  switch (v->data_type) {
    case MAT_T_DOUBLE:
      return Widen<double>(v->data, n, out->data);
    case MAT_T_SINGLE:
      return Widen<float>(v->data, n, out->data);
    case MAT_T_INT8:
      return Widen<int8_t>(v->data, n, out->data);
    case MAT_T_UINT8:
      return Widen<uint8_t>(v->data, n, out->data);
    case MAT_T_INT16:
      return Widen<int16_t>(v->data, n, out->data);
    case MAT_T_UINT16:
      return Widen<uint16_t>(v->data, n, out->data);
    case MAT_T_INT32:
      return Widen<int32_t>(v->data, n, out->data);
    case MAT_T_UINT32:
      return Widen<uint32_t>(v->data, n, out->data);
    case MAT_T_INT64:
      return Widen<int64_t>(v->data, n, out->data);
    case MAT_T_UINT64:
      return Widen<uint64_t>(v->data, n, out->data);
    default:
      out->bad_data_type = static_cast<int>(v->data_type);
  }
}

void Convert(const matvar_t* v, MatValue* out) {
  if (v == nullptr) return;  // kAbsent
  size_t n = 1;
  for (int i = 0; i < v->rank; ++i) {
    out->dims.push_back(v->dims[i]);
    n *= v->dims[i];
  }
  if (v->class_type == MAT_C_CELL) {
    out->kind = MatValue::kCell;
    out->items.resize(n);
    for (size_t i = 0; i < n; ++i) {
      Convert(Mat_VarGetCell(const_cast<matvar_t*>(v), static_cast<int>(i)), &out->items[i]);
    }
  } else if (v->class_type == MAT_C_STRUCT) {
    out->kind = MatValue::kStruct;
    const unsigned nfields = Mat_VarGetNumberOfFields(const_cast<matvar_t*>(v));
    char* const* names = Mat_VarGetStructFieldnames(v);
    for (unsigned f = 0; f < nfields; ++f) out->fields.emplace_back(names[f]);
    out->items.resize(n * nfields);
    for (size_t e = 0; e < n; ++e) {
      for (unsigned f = 0; f < nfields; ++f) {
        Convert(Mat_VarGetStructFieldByIndex(const_cast<matvar_t*>(v), f, e),
                &out->items[e * nfields + f]);
      }
    }
  } else if (IsNumericClass(v->class_type)) {
    out->kind = MatValue::kNumeric;
    out->is_complex = v->isComplex != 0;
    out->is_logical = v->isLogical != 0;
    WidenData(v, n, out);
  } else {
    out->kind = MatValue::kOther;
  }
}

bool MatVariables(const std::string& path, std::vector<std::string>* names) {
  MatPtr mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) return false;
  while (matvar_t* info = Mat_VarReadNextInfo(mat.get())) {
    if (info->name) names->emplace_back(info->name);
    Mat_VarFree(info);
  }
  return true;
}

bool MatRead(const std::string& path, const std::string& name, MatValue* out) {
  MatPtr mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) return false;
  VarPtr v(Mat_VarRead(mat.get(), name.c_str()));
  if (!v) return false;
  Convert(v.get(), out);
  return true;
}

struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};

// The bytes of entry i, or the status that says why not.
int ReadEntry(zip_t* z, zip_uint64_t i, std::string* bytes) {
  zip_stat_t st;
  if (zip_stat_index(z, i, 0, &st) != 0) return NpzMember::kUnreadable;
  zip_file_t* f = zip_fopen_index(z, i, 0);
  if (!f) return NpzMember::kUnreadable;
  bytes->assign(static_cast<size_t>(st.size), '\0');
  const zip_int64_t got = zip_fread(f, bytes->data(), st.size);
  zip_fclose(f);
  if (got < 0 || static_cast<zip_uint64_t>(got) != st.size) return NpzMember::kDamaged;
  return NpzMember::kRead;
}

bool NpzMembers(const std::string& path, const std::string& only, std::vector<NpzMember>* out,
                int* zip_error) {
  *zip_error = 0;
  std::unique_ptr<zip_t, ZipCloser> z(zip_open(path.c_str(), ZIP_RDONLY, zip_error));
  if (!z) return false;
  const zip_int64_t n = zip_get_num_entries(z.get(), 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    std::string name = zip_get_name(z.get(), static_cast<zip_uint64_t>(i), 0);
    if (name.size() < 4 || name.compare(name.size() - 4, 4, ".npy") != 0) continue;
    name.resize(name.size() - 4);
    NpzMember& m = out->emplace_back();
    m.name = std::move(name);
    if (!only.empty() && m.name != only) {
      m.status = NpzMember::kSkipped;
      continue;
    }
    m.status = ReadEntry(z.get(), static_cast<zip_uint64_t>(i), &m.bytes);
    if (m.status != NpzMember::kRead) break;
  }
  return true;
}

const ArraysApi kApi{&MatVariables, &MatRead, &NpzMembers};

}  // namespace
}  // namespace pbdvr::session

PBDVR_PLUGIN_ENTRY(arrays, pbdvr::session::ArraysApi, pbdvr::session::kApi)
