// `pbdvr import` of MATLAB and NumPy files written by Octave and NumPy themselves: each gives
// the same demonstrations (byte for byte, through `export --what demos`) as the equivalent
// CSV. Skips only when octave-cli, or a python3 with NumPy, is absent (scripts/install-deps.sh
// installs both, so CI does not skip).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

bool Runs(const std::string& command) {
  return std::system((command + " >/dev/null 2>&1").c_str()) == 0;
}

std::string Python() {
  for (const char* p : {"/usr/bin/python3", "python3"}) {
    if (Runs(std::string(p) + " -c 'import numpy'")) return p;
  }
  return "";
}

class ArrayImportCli : public ::testing::Test {
 protected:
  void SetUp() override {
    // Three demos of 7, 12 and 4 samples: t, x, y, z with a t that is not 1/rate.
    std::string csv = "demo,t,x,y,z\n";
    for (int k = 1; k <= 3; ++k) {
      const int n = k == 1 ? 7 : k == 2 ? 12 : 4;
      for (int i = 0; i < n; ++i) {
        csv += std::to_string(k) + "," + std::to_string(0.02 * i + 0.001 * k) + "," +
               std::to_string(0.1 * k - 0.013 * i) + "," + std::to_string(0.25 + 0.007 * i * i) +
               "," + std::to_string(-0.05 * k + 0.011 * i) + "\n";
      }
    }
    WriteText(dir_.Path("demos.csv"), csv);
    const auto r = RunPbdvr({"import", dir_.Path("demos.csv"), "-o", dir_.Path("csv.db")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    reference_ = Export("csv.db");
    ASSERT_NE(reference_.find("\n3,"), std::string::npos);
  }

  std::string Export(const std::string& db) {
    const auto r =
        RunPbdvr({"export", dir_.Path(db), "--what", "demos", "-o", dir_.Path(db + ".csv")});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return ReadText(dir_.Path(db + ".csv"));
  }

  // Imports `file` (in the temp dir) with `extra` flags and checks it equals the CSV import.
  void ExpectSameAsCsv(const std::string& file, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"import", dir_.Path(file), "-o", dir_.Path(file + ".db")};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = RunPbdvr(args);
    ASSERT_EQ(r.exit_code, 0) << file << ": " << r.err;
    EXPECT_EQ(Export(file + ".db"), reference_) << file;
  }

  std::string RunIn(const std::string& command) { return "cd '" + dir_.dir() + "' && " + command; }

  TempDir dir_;
  std::string reference_;
};

TEST_F(ArrayImportCli, OctaveMatFilesV6V7CellStructAndThreeD) {
  if (!Runs("octave-cli --version")) GTEST_SKIP() << "octave-cli is not installed";
  const std::string script =
      "d = dlmread('demos.csv', ',', 1, 0); ids = unique(d(:,1), 'stable');"
      "demos = cell(1, numel(ids)); n = 0;"
      "for k = 1:numel(ids), r = d(d(:,1) == ids(k), 2:5); demos{k} = r'; n = max(n, rows(r)); "
      "end;"
      "save('-v7', 'cell7.mat', 'demos'); save('-v6', 'cell6.mat', 'demos');"
      "trials = struct('pos', demos); save('-v7', 'struct7.mat', 'trials');"
      "cube = nan(numel(ids), n, 4);"
      "for k = 1:numel(ids), cube(k, 1:columns(demos{k}), :) = demos{k}'; end;"
      "save('-v7', 'cube7.mat', 'cube'); x = 1; save('-v7', 'two.mat', 'cube', 'x');";
  ASSERT_TRUE(Runs(RunIn("octave-cli --no-gui --quiet --eval \"" + script + "\"")));
  ExpectSameAsCsv("cell7.mat");  // 4 x N matrices: dims-by-samples, guessed from the shape
  ExpectSameAsCsv("cell6.mat", {"--import.orientation", "dims-by-samples"});
  ExpectSameAsCsv("struct7.mat");
  ExpectSameAsCsv("cube7.mat");  // demos x samples x dims, NaN-padded
  ExpectSameAsCsv("two.mat", {"--import.variable", "cube"});
  // Two variables and no --import.variable: exit 1, one line naming both, nothing written.
  const auto r = RunPbdvr({"import", dir_.Path("two.mat"), "-o", dir_.Path("x.db")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("cube, x"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(dir_.Path("x.db")));
}

TEST_F(ArrayImportCli, NumpyNpyNpzAndAMatV73FromH5py) {
  const std::string py = Python();
  if (py.empty()) GTEST_SKIP() << "no python3 with NumPy";
  const std::string script =
      "import numpy as np\n"
      "d = np.loadtxt('demos.csv', delimiter=',', skiprows=1)\n"
      "ids = list(dict.fromkeys(d[:, 0]))\n"
      "demos = [d[d[:, 0] == i][:, 1:5] for i in ids]\n"
      "np.savez('plain.npz', *demos)\n"
      "np.savez_compressed('packed.npz', *demos)\n"
      "n = max(len(x) for x in demos)\n"
      "cube = np.full((len(demos), n, 4), np.nan)\n"
      "for k, x in enumerate(demos): cube[k, :len(x)] = x\n"
      "np.save('cube.npy', cube)\n"
      "np.save('cube_f.npy', np.asfortranarray(cube))\n"
      "np.save('one.npy', demos[0])\n"
      "try:\n"
      "  import h5py\n"
      "except ImportError:\n"
      "  raise SystemExit(0)\n"
      "with h5py.File('cube73.mat', 'w', userblock_size=512) as f:\n"
      "  ds = f.create_dataset('cube', data=cube.T)\n"  // MATLAB's dims, reversed in HDF5
      // MATLAB's class attribute: a NUL-terminated fixed string (libmatio reads it so).
      "  tid = h5py.h5t.C_S1.copy(); tid.set_size(6)\n"
      "  a = h5py.h5a.create(ds.id, b'MATLAB_class', tid, h5py.h5s.create(h5py.h5s.SCALAR))\n"
      "  a.write(np.array(b'double', dtype='|S6'), mtype=tid)\n"
      "head = b'MATLAB 7.3 MAT-file, written by the pbdvr test with h5py'.ljust(116, b' ')\n"
      "with open('cube73.mat', 'r+b') as f: f.write((head + bytes(8) + b'\\x00\\x02IM')"
      ".ljust(512, b'\\x00'))\n";
  WriteText(dir_.Path("make.py"), script);
  ASSERT_TRUE(Runs(RunIn(py + " make.py")));
  ExpectSameAsCsv("plain.npz");
  ExpectSameAsCsv("packed.npz");
  ExpectSameAsCsv("cube.npy");
  ExpectSameAsCsv("cube_f.npy");
  if (Exists(dir_.Path("cube73.mat"))) {
    ExpectSameAsCsv("cube73.mat");
  } else {
    std::fprintf(stderr, "note: python3-h5py absent: the v7.3 file was not written\n");
  }
  // One demo alone: the first demo of the CSV.
  const auto r = RunPbdvr({"import", dir_.Path("one.npy"), "-o", dir_.Path("one.db")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string one = Export("one.db");
  EXPECT_EQ(one, reference_.substr(0, one.size()));
  EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 1 + 7);
}

TEST_F(ArrayImportCli, OptionsAndErrors) {
  const std::string py = Python();
  if (py.empty()) GTEST_SKIP() << "no python3 with NumPy";
  WriteText(dir_.Path("make.py"),
            "import numpy as np\n"
            "np.save('mm.npy', np.array([[1000., 0, 0, 9], [2000., 0, 0, 9], [3000., 5, 0, 9], "
            "[4000., 0, 7, 9], [5000., 0, 0, 9]]))\n"
            "np.save('obj.npy', np.array([np.zeros((3, 3)), np.zeros((4, 3))], dtype=object), "
            "allow_pickle=True)\n");
  ASSERT_TRUE(Runs(RunIn(py + " make.py")));
  // x,y,z in mm plus a column to skip, at 50 Hz.
  auto r = RunPbdvr({"import", dir_.Path("mm.npy"), "--import.columns", "x,y,z,-", "--import.units",
                     "mm", "--rate-hz", "50", "-o", dir_.Path("mm.db")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string mm = Export("mm.db");
  EXPECT_NE(mm.find("1,0.04,3,0.005,0\n"), std::string::npos) << mm;
  r = RunPbdvr({"import", dir_.Path("obj.npy"), "-o", dir_.Path("obj.db")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("object array"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(dir_.Path("obj.db")));
  r = RunPbdvr({"import", dir_.Path("mm.npy"), "--import.units", "ft", "-o", dir_.Path("f.db")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
}

}  // namespace
}  // namespace pbdvr::testing
