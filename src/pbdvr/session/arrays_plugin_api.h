#pragma once
// The array-file plugin's interface (pbdvr/core/plugin.h): libmatio (which brings HDF5, curl,
// GnuTLS and Kerberos: 35 shared libraries) and libzip, in libpbdvr_arrays.so, loaded only by
// processes that read .mat or .npz files (array_import.cc).

#include <cstddef>
#include <string>
#include <vector>

namespace pbdvr::session {

// A MATLAB variable as libmatio read it, in plain types.
struct MatValue {
  enum Kind : int { kAbsent, kNumeric, kCell, kStruct, kOther };
  int kind = kAbsent;  // kOther: text, sparse, function handles, objects
  bool is_complex = false, is_logical = false;
  std::vector<size_t> dims;
  std::vector<double> data;         // kNumeric: every element widened to double, column-major
  bool data_missing = false;        // kNumeric with elements whose data libmatio did not read
  int bad_data_type = -1;           // kNumeric stored as a matio data type that is not a number
  std::vector<std::string> fields;  // kStruct: field names in order
  // kCell: the cells in order; kStruct: element e's field f at e * fields.size() + f.
  std::vector<MatValue> items;
};

// One .npy member of a .npz archive, in archive order.
struct NpzMember {
  enum Status : int { kRead, kSkipped, kUnreadable, kDamaged };
  std::string name;  // without ".npy"
  int status = kRead;
  std::string bytes;  // kRead: the member's .npy bytes
};

struct ArraysApi {
  static constexpr const char* kName = "arrays";
  static constexpr int kAbi = 1;
  // The variables of a MATLAB file in file order; false when libmatio cannot open it.
  bool (*mat_variables)(const std::string& path, std::vector<std::string>* names) = nullptr;
  // Variable `name` whole; false when it could not be read.
  bool (*mat_read)(const std::string& path, const std::string& name, MatValue* out) = nullptr;
  // The .npy members (only those named `only` read, when it is not empty), up to and with the
  // first that cannot be read; false (and libzip's error code) when it is not a zip archive.
  bool (*npz_members)(const std::string& path, const std::string& only, std::vector<NpzMember>* out,
                      int* zip_error) = nullptr;
};

}  // namespace pbdvr::session
