#pragma once
// Demonstrations from numeric array files, as public recordings ship them (datasets/README.md,
// "MATLAB and NumPy demonstrations"):
//   .mat  MATLAB v5/v7 (what Octave writes with save -v6 / -v7) and v7.3 (HDF5), read by
//         Debian's libmatio: a cell array or a struct array of matrices (one per demo, D x N
//         or N x D), a 3-D array demos x samples x dims, or one 2-D matrix (one demo);
//   .npy  one NumPy array: 2-D (one demo, samples x dims) or 3-D (demos x samples x dims);
//   .npz  a NumPy archive (np.savez / np.savez_compressed, read by libzip): every 2-D array
//         is one demo in archive order, or one 3-D array holds them all.
// Each sample's values are named by `columns` (t, x, y, z; `-` skips a value); positions are
// scaled from `units` to metres. Samples that are NaN in every value at the end of a demo are
// padding (3-D arrays of demos of unequal length) and are dropped; any other NaN is an error.

#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/session/demos.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::session {

// How a 2-D matrix holds its samples (ArrayImportOptions::orientation).
enum class ArrayOrientation { kAuto, kSamplesByDims, kDimsBySamples };
inline constexpr EnumName<ArrayOrientation> kArrayOrientationNames[] = {
    {ArrayOrientation::kAuto, "auto"},
    {ArrayOrientation::kSamplesByDims, "samples-by-dims"},
    {ArrayOrientation::kDimsBySamples, "dims-by-samples"}};
// The orientation's option name ("auto", ...); empty for a value outside the enum.
inline std::string_view ToString(ArrayOrientation o) { return NameOf(o, kArrayOrientationNames); }

struct ArrayImportOptions {
  // .mat variable or .npz array to read (empty: the file's only one; in .npz every 2-D array).
  std::string variable;
  // Struct arrays: the field holding each demo's matrix (empty: the only numeric field).
  std::string field;
  // Names of each sample's values in order, from t, x, y, z and `-` (skipped); "auto": x,y,z
  // for 3 values, t,x,y,z for 4. Without x or y it is an error; without z, z = 0.
  std::string columns = "auto";
  // 2-D matrices: "auto" (the side whose length equals the number of columns), "dims-by-samples"
  // (D x N, one sample per column as MATLAB users often store them) or "samples-by-dims".
  ArrayOrientation orientation = ArrayOrientation::kAuto;
  LengthUnit units = LengthUnit::kMetre;  // of x, y, z (t is always seconds)
  double rate_hz = 100.0;                 // sample rate when there is no t column
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

// True for the file names this reader handles (.mat, .npy, .npz, any letter case).
bool IsArrayFile(const std::string& path);

// Demos numbered 1..K in file order. Errors name the file, the variable and the demo/sample.
std::vector<Demonstration> ReadArrayDemonstrations(const std::string& path,
                                                   const ArrayImportOptions& options);

}  // namespace pbdvr::session
