// .mat / .npy / .npz demonstrations. The files are written here by independent writers: .npy
// bytes from the format's specification (NEP 1), .npz by libzip, .mat by libmatio's writer
// (v5 and v7.3); the CLI tests add files written by Octave and NumPy themselves.

#include "pbdvr/session/array_import.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <matio.h>
#include <zip.h>

#include "pbdvr/core/error.h"
#include "testing/temp_dir.h"

namespace pbdvr::session {
namespace {

std::string Tmp(const std::string& name) { return testing::SuiteTempPath("array", name); }

// A version 1.0 .npy file: magic, header length, the dict padded to a multiple of 64, data.
std::string Npy(const std::string& descr, bool fortran, const std::vector<size_t>& shape,
                const void* data, size_t bytes) {
  std::string dims;
  for (size_t d : shape) dims += std::to_string(d) + ", ";
  if (shape.size() > 1) dims.resize(dims.size() - 2);
  if (shape.size() == 1) dims.resize(dims.size() - 1);
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") +
                     ", 'shape': (" + dims + "), }";
  while ((10 + dict.size() + 1) % 64 != 0) dict += ' ';
  dict += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(dict.size() & 0xff);
  out += static_cast<char>(dict.size() >> 8);
  out += dict;
  out.append(static_cast<const char*>(data), bytes);
  return out;
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

void WriteNpz(const std::string& path, const std::vector<std::pair<std::string, std::string>>& m) {
  int err = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  ASSERT_NE(z, nullptr);
  for (const auto& [name, bytes] : m) {
    zip_source_t* s = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
    ASSERT_GE(zip_file_add(z, (name + ".npy").c_str(), s, ZIP_FL_OVERWRITE), 0);
  }
  ASSERT_EQ(zip_close(z), 0);
}

// Samples (x, y, z) of a test demo: sample n of demo k.
Eigen::Vector3d P(int k, int n) { return {0.1 * k + 0.01 * n, -0.2 * k + 0.003 * n * n, 0.5}; }

TEST(ArrayImport, Npy2DIsOneDemoSampledAtTheRate) {
  std::vector<double> v;  // 5 x 3, C order
  for (int n = 0; n < 5; ++n) {
    const auto p = P(1, n);
    v.insert(v.end(), {p.x(), p.y(), p.z()});
  }
  const std::string path = Tmp("one.npy");
  WriteBytes(path, Npy("<f8", false, {5, 3}, v.data(), v.size() * 8));
  ArrayImportOptions o;
  o.rate_hz = 50;
  const auto demos = ReadArrayDemonstrations(path, o);
  ASSERT_EQ(demos.size(), 1u);
  ASSERT_EQ(demos[0].position_m.size(), 5u);
  EXPECT_EQ(demos[0].index, 1);
  for (int n = 0; n < 5; ++n) {
    EXPECT_EQ(demos[0].position_m[n], P(1, n));
    EXPECT_DOUBLE_EQ(demos[0].t_s[n], n / 50.0);
  }
}

TEST(ArrayImport, Npy3DWithTimeColumnAndNaNPadding) {
  // 2 demos x 4 samples x (t, x, y, z); the second demo has 3 samples and one padding row.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> v;
  for (int k = 1; k <= 2; ++k) {
    for (int n = 0; n < 4; ++n) {
      if (k == 2 && n == 3) {
        v.insert(v.end(), {nan, nan, nan, nan});
        continue;
      }
      const auto p = P(k, n);
      v.insert(v.end(), {0.25 * n, p.x(), p.y(), p.z()});
    }
  }
  const std::string path = Tmp("three.npy");
  WriteBytes(path, Npy("<f8", false, {2, 4, 4}, v.data(), v.size() * 8));
  ArrayImportOptions o;
  o.units = LengthUnit::kCentimetre;
  const auto demos = ReadArrayDemonstrations(path, o);
  ASSERT_EQ(demos.size(), 2u);
  EXPECT_EQ(demos[1].position_m.size(), 3u);
  EXPECT_EQ(demos[1].index, 2);
  EXPECT_DOUBLE_EQ(demos[1].t_s[2], 0.5);
  EXPECT_NEAR((demos[1].position_m[2] - P(2, 2) * 0.01).norm(), 0, 1e-15);
  // A NaN inside the data is an error that names the demo and the sample.
  v[4 * 1 + 2] = nan;
  WriteBytes(path, Npy("<f8", false, {2, 4, 4}, v.data(), v.size() * 8));
  try {
    ReadArrayDemonstrations(path, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("demo 1 sample 2"), std::string::npos) << e.what();
  }
}

TEST(ArrayImport, NpyFortranOrderFloat32AndBigEndian) {
  // 5 samples x 3, column-major float32.
  std::vector<float> f(15);
  for (int n = 0; n < 5; ++n) {
    for (int d = 0; d < 3; ++d) f[n + 5 * d] = static_cast<float>(n * 10 + d);
  }
  const std::string path = Tmp("f.npy");
  WriteBytes(path, Npy("<f4", true, {5, 3}, f.data(), f.size() * 4));
  auto demos = ReadArrayDemonstrations(path, {});
  ASSERT_EQ(demos[0].position_m.size(), 5u);
  EXPECT_EQ(demos[0].position_m[3], Eigen::Vector3d(30, 31, 32));
  // The same values as big-endian int32, C order.
  std::vector<unsigned char> be;
  for (int n = 0; n < 5; ++n) {
    for (int d = 0; d < 3; ++d) {
      const uint32_t x = static_cast<uint32_t>(n * 10 + d);
      be.insert(be.end(), {static_cast<unsigned char>(x >> 24), static_cast<unsigned char>(x >> 16),
                           static_cast<unsigned char>(x >> 8), static_cast<unsigned char>(x)});
    }
  }
  WriteBytes(path, Npy(">i4", false, {5, 3}, be.data(), be.size()));
  demos = ReadArrayDemonstrations(path, {});
  EXPECT_EQ(demos[0].position_m[2], Eigen::Vector3d(20, 21, 22));
}

TEST(ArrayImport, NpyBadFilesAreOneLineErrors) {
  const std::string path = Tmp("bad.npy");
  const char junk[8] = {};
  WriteBytes(path, Npy("|O", false, {2}, junk, 8));
  try {
    ReadArrayDemonstrations(path, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("object array"), std::string::npos) << e.what();
  }
  std::vector<double> v(6, 1.0);
  WriteBytes(path, Npy("<f8", false, {5, 3}, v.data(), v.size() * 8));  // 15 values, 6 given
  EXPECT_THROW(ReadArrayDemonstrations(path, {}), Error);
  WriteBytes(path, "not numpy at all");
  EXPECT_THROW(ReadArrayDemonstrations(path, {}), Error);
}

TEST(ArrayImport, NpzHoldsOneDemoPerArrayInArchiveOrder) {
  std::vector<std::pair<std::string, std::string>> members;
  std::vector<std::vector<double>> keep;
  for (int k = 1; k <= 3; ++k) {
    keep.emplace_back();
    for (int n = 0; n < 6 + k; ++n) {
      const auto p = P(k, n);
      keep.back().insert(keep.back().end(), {p.x(), p.y(), p.z()});
    }
    members.push_back(
        {"arr_" + std::to_string(k - 1), Npy("<f8", false, {static_cast<size_t>(6 + k), 3},
                                             keep.back().data(), keep.back().size() * 8)});
  }
  const std::string path = Tmp("d.npz");
  WriteNpz(path, members);
  const auto demos = ReadArrayDemonstrations(path, {});
  ASSERT_EQ(demos.size(), 3u);
  for (int k = 1; k <= 3; ++k) {
    ASSERT_EQ(demos[k - 1].position_m.size(), static_cast<size_t>(6 + k));
    EXPECT_EQ(demos[k - 1].position_m.back(), P(k, 5 + k));
  }
  ArrayImportOptions only;
  only.variable = "arr_2";
  const auto one = ReadArrayDemonstrations(path, only);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].position_m.size(), 9u);
  only.variable = "nope";
  EXPECT_THROW(ReadArrayDemonstrations(path, only), Error);
}

matvar_t* MatMatrix(const char* name, size_t rows, size_t cols, std::vector<double>& data) {
  size_t dims[2] = {rows, cols};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), 0);
}

// Demo k as a D x N (dims-by-samples) column-major matrix, as MATLAB users store them.
std::vector<double> DimsBySamples(int k, int samples) {
  std::vector<double> v(3 * samples);
  for (int n = 0; n < samples; ++n) {
    const auto p = P(k, n);
    v[3 * n] = p.x();
    v[3 * n + 1] = p.y();
    v[3 * n + 2] = p.z();
  }
  return v;
}

void WriteMatCell(const std::string& path, mat_ft version) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, version);
  ASSERT_NE(mat, nullptr);
  size_t dims[2] = {1, 2};
  matvar_t* cell = Mat_VarCreate("demos", MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0);
  std::vector<double> a = DimsBySamples(1, 7), b = DimsBySamples(2, 5);
  Mat_VarSetCell(cell, 0, MatMatrix("", 3, 7, a));
  Mat_VarSetCell(cell, 1, MatMatrix("", 3, 5, b));
  ASSERT_EQ(Mat_VarWrite(mat, cell, MAT_COMPRESSION_NONE), 0);
  Mat_VarFree(cell);
  Mat_Close(mat);
}

void ExpectCellDemos(const std::vector<Demonstration>& demos, double scale) {
  ASSERT_EQ(demos.size(), 2u);
  ASSERT_EQ(demos[0].position_m.size(), 7u);
  ASSERT_EQ(demos[1].position_m.size(), 5u);
  for (int n = 0; n < 5; ++n) {
    EXPECT_NEAR((demos[1].position_m[n] - scale * P(2, n)).norm(), 0, 1e-15);
  }
}

TEST(ArrayImport, MatV5CellOfDimsBySamplesMatrices) {
  const std::string path = Tmp("cell5.mat");
  WriteMatCell(path, MAT_FT_MAT5);
  ArrayImportOptions o;
  o.units = LengthUnit::kMillimetre;
  ExpectCellDemos(ReadArrayDemonstrations(path, o), 0.001);
}

TEST(ArrayImport, MatV73CellOfMatrices) {
  const std::string path = Tmp("cell73.mat");
  WriteMatCell(path, MAT_FT_MAT73);
  ExpectCellDemos(ReadArrayDemonstrations(path, {}), 1.0);
}

TEST(ArrayImport, MatStructArrayAndThreeDArray) {
  const std::string path = Tmp("struct.mat");
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  ASSERT_NE(mat, nullptr);
  const char* fields[2] = {"pos", "label"};
  size_t sdims[2] = {2, 1};
  matvar_t* s = Mat_VarCreateStruct("trials", 2, sdims, fields, 2);
  std::vector<double> a = DimsBySamples(1, 6), b = DimsBySamples(2, 5);
  std::vector<double> la = {1}, lb = {2};
  Mat_VarSetStructFieldByName(s, "pos", 0, MatMatrix("pos", 3, 6, a));
  Mat_VarSetStructFieldByName(s, "pos", 1, MatMatrix("pos", 3, 5, b));
  Mat_VarSetStructFieldByName(s, "label", 0, MatMatrix("label", 1, 1, la));
  Mat_VarSetStructFieldByName(s, "label", 1, MatMatrix("label", 1, 1, lb));
  ASSERT_EQ(Mat_VarWrite(mat, s, MAT_COMPRESSION_ZLIB), 0);
  Mat_VarFree(s);
  // demos x samples x dims, column-major: element (k, n, d) at k + 2 * (n + 4 * d).
  std::vector<double> cube(2 * 4 * 3);
  for (int k = 0; k < 2; ++k) {
    for (int n = 0; n < 4; ++n) {
      const auto p = P(k + 1, n);
      for (int d = 0; d < 3; ++d) cube[k + 2 * (n + 4 * d)] = p[d];
    }
  }
  size_t cdims[3] = {2, 4, 3};
  matvar_t* c = Mat_VarCreate("cube", MAT_C_DOUBLE, MAT_T_DOUBLE, 3, cdims, cube.data(), 0);
  ASSERT_EQ(Mat_VarWrite(mat, c, MAT_COMPRESSION_NONE), 0);
  Mat_VarFree(c);
  Mat_Close(mat);

  EXPECT_THROW(ReadArrayDemonstrations(path, {}), Error);  // two variables: which one?
  ArrayImportOptions o;
  o.variable = "trials";
  EXPECT_THROW(ReadArrayDemonstrations(path, o), Error);  // two numeric fields: which one?
  o.field = "pos";
  const auto demos = ReadArrayDemonstrations(path, o);
  ASSERT_EQ(demos.size(), 2u);
  EXPECT_EQ(demos[0].position_m.size(), 6u);
  EXPECT_EQ(demos[1].position_m[4], P(2, 4));
  o = {};
  o.variable = "cube";
  const auto from_cube = ReadArrayDemonstrations(path, o);
  ASSERT_EQ(from_cube.size(), 2u);
  EXPECT_EQ(from_cube[1].position_m[3], P(2, 3));
}

TEST(ArrayImport, ColumnsAndOrientationOptions) {
  // 3 x 3 cannot tell samples from values by itself.
  std::vector<double> sq = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  const std::string path = Tmp("sq.npy");
  WriteBytes(path, Npy("<f8", false, {3, 3}, sq.data(), sq.size() * 8));
  try {
    ReadArrayDemonstrations(path, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--orientation"), std::string::npos) << e.what();
  }
  ArrayImportOptions o;
  o.orientation = ArrayOrientation::kDimsBySamples;
  auto demos = ReadArrayDemonstrations(path, o);
  EXPECT_EQ(demos[0].position_m[1], Eigen::Vector3d(1, 4, 7));
  // 6 values per sample: z, skipped, x, skipped, y, t (a column order of another rig).
  std::vector<double> six = {3, 9, 1, 9, 2, 0.0, 6, 9, 4, 9, 5, 0.5};
  WriteBytes(path, Npy("<f8", false, {2, 6}, six.data(), six.size() * 8));
  EXPECT_THROW(ReadArrayDemonstrations(path, {}), Error);  // auto knows 3 or 4 values only
  o = {};
  o.columns = "z,-,x,-,y,t";
  demos = ReadArrayDemonstrations(path, o);
  ASSERT_EQ(demos[0].position_m.size(), 2u);
  EXPECT_EQ(demos[0].position_m[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_DOUBLE_EQ(demos[0].t_s[1], 0.5);
  o.columns = "x,y,q";
  EXPECT_FALSE(o.Check().empty());
  o.columns = "auto";
  o.units = static_cast<LengthUnit>(9);  // no such unit
  EXPECT_FALSE(o.Check().empty());
}

TEST(ArrayImport, TimeMustIncrease) {
  std::vector<double> v = {0.0, 1, 2, 3, 0.1, 1, 2, 3, 0.1, 1, 2, 3, 0.3, 1, 2, 3, 0.4, 1, 2, 3};
  const std::string path = Tmp("t.npy");
  WriteBytes(path, Npy("<f8", false, {5, 4}, v.data(), v.size() * 8));
  try {
    ReadArrayDemonstrations(path, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("demo 1 sample 3"), std::string::npos) << e.what();
  }
}

TEST(ArrayImport, KnowsItsExtensions) {
  EXPECT_TRUE(IsArrayFile("a/b.MAT"));
  EXPECT_TRUE(IsArrayFile("x.npz"));
  EXPECT_TRUE(IsArrayFile("x.npy"));
  EXPECT_FALSE(IsArrayFile("x.csv"));
  EXPECT_FALSE(IsArrayFile("dir.mat/x"));
}

}  // namespace
}  // namespace pbdvr::session
