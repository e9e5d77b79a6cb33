// Inputs must be regular files: folders, FIFOs and devices are refused at once with one line
// naming the path and what it is (a FIFO would otherwise block the reader forever).

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "testing/temp_dir.h"

namespace pbdvr {
namespace {
namespace fs = std::filesystem;

class RegularFile : public ::testing::Test {
 protected:
  std::string Path(const std::string& name) const { return dir_.Path(name); }
  pbdvr::testing::TempDir dir_;
};

// The message of the Error `f` throws ("" when it does not throw).
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST_F(RegularFile, RefusesFolderFifoAndDevicesWithOneLine) {
  fs::create_directory(Path("walks.csv"));
  ASSERT_EQ(::mkfifo(Path("pipe.csv").c_str(), 0600), 0);
  const struct {
    std::string path, expect;
  } cases[] = {
      {Path("walks.csv"), "walks.csv is a folder: expected a CSV file"},
      {Path("pipe.csv"), "is a named pipe (FIFO), not a regular file"},
      {"/dev/null", "/dev/null is a character device, not a regular file"},
      {Path("absent.csv"), "absent.csv: no such file"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.path);
    // No writer ever opens the FIFO: a reader that opened it would hang here.
    const std::string csv = ErrorOf([&] { ReadCsv(c.path); });
    EXPECT_NE(csv.find(c.expect), std::string::npos) << csv;
    EXPECT_EQ(csv.find('\n'), std::string::npos) << csv;
    const std::string raw = ErrorOf([&] { ReadFile(c.path); });
    EXPECT_NE(raw.find(c.path), std::string::npos) << raw;
    EXPECT_FALSE(raw.empty());
  }
}

TEST_F(RegularFile, ReadsRegularFilesWhole) {
  std::string big(200000, 'a');
  big += "\nend";
  std::ofstream(Path("big.txt"), std::ios::binary) << big;
  EXPECT_EQ(ReadRegularFile(Path("big.txt")), big);
  std::ofstream(Path("t.csv")) << "a,b\n1,2\n";
  EXPECT_EQ(ReadCsv(Path("t.csv")).num_rows(), 1u);
  RequireRegularFile(Path("t.csv"));  // does not throw
}

TEST_F(RegularFile, OutputsSayWhenAFolderOrFileIsInTheWay) {
  fs::create_directory(Path("out.csv"));
  EXPECT_NE(ErrorOf([&] {
              WriteFileAtomic(Path("out.csv"), "x");
            }).find("out.csv is a folder: expected a file to write"),
            std::string::npos);
  std::ofstream(Path("results")) << "x";
  EXPECT_NE(
      ErrorOf([&] { AtomicDir d(Path("results")); }).find("results is a file: expected a folder"),
      std::string::npos);
}

}  // namespace
}  // namespace pbdvr
