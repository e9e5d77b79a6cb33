// `pbdvr report thesis --quick` gives the same bytes on one and on two threads, apart from
// the measured run times of the experiment-5 table. Slow (the whole quick report twice, about
// a minute of CPU): its own binary, so that the other CLI tests stay fast.

#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

namespace fs = std::filesystem;

// Every file of a report by relative path, but the run-time files (`*_timing.csv`, untracked
// wall-clock times that differ on every run).
std::map<std::string, std::string> ReadReport(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = fs::relative(e.path(), dir).string();
    if (name.ends_with("_timing.csv")) continue;
    files[name] = ReadText(e.path());
  }
  return files;
}

TEST(ThreadsReport, QuickReportIsTheSameOnOneAndTwoThreads) {
  TempDir t;
  for (const char* threads : {"1", "2"}) {
    const auto r = RunPbdvr({"--threads", threads, "report", "thesis", "--quick", "-o",
                             t.Path(std::string("report") + threads)});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto one = ReadReport(t.Path("report1")), two = ReadReport(t.Path("report2"));
  ASSERT_FALSE(one.empty());
  EXPECT_EQ(one.size(), two.size());
  for (const auto& [name, text] : one) {
    const auto it = two.find(name);
    ASSERT_NE(it, two.end()) << name;
    EXPECT_TRUE(text == it->second) << name << " differs between 1 and 2 threads";
  }
}

}  // namespace
}  // namespace pbdvr::testing
