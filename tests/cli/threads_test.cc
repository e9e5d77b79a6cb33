// `--threads N` changes only the speed: learn and the report give the same bytes on one and
// on two threads.

#include <filesystem>
#include <map>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

namespace fs = std::filesystem;

// Every file under `dir`, by relative path; the "# command: ..." line that records the
// command line (which names the thread count and the output folder) left out.
std::map<std::string, std::string> ReadTree(const std::string& dir) {
  std::map<std::string, std::string> files;
  const std::regex command("(^|\n)# command: [^\n]*");
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) {
      files[fs::relative(e.path(), dir).string()] =
          std::regex_replace(ReadText(e.path()), command, "$1");
    }
  }
  return files;
}

void ExpectSameTrees(const std::map<std::string, std::string>& a,
                     const std::map<std::string, std::string>& b) {
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a.size(), b.size());
  for (const auto& [name, text] : a) {
    const auto it = b.find(name);
    ASSERT_NE(it, b.end()) << name;
    EXPECT_TRUE(text == it->second) << name << " differs between 1 and 2 threads";
  }
}

TEST(Threads, LearnWritesTheSameBytesOnOneAndTwoThreads) {
  TempDir t;
  ASSERT_EQ(RunPbdvr({"synth", "ch4-exp4", "--seed", "2", "-o", t.Path("exp4.csv")}).exit_code, 0);
  for (const char* threads : {"1", "2"}) {
    const auto r = RunPbdvr({"--threads", threads, "learn", t.Path("exp4.csv"), "--seed", "5", "-o",
                             t.Path(std::string("learn") + threads)});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  ExpectSameTrees(ReadTree(t.Path("learn1")), ReadTree(t.Path("learn2")));
  // The cluster command too (eq. 4.1 matrix and linkage), with DTW as well.
  for (const char* threads : {"1", "2"}) {
    const std::string s(threads);
    ASSERT_EQ(
        RunPbdvr({"--threads", threads, "cluster", t.Path("exp4.csv"), "--distance.metric", "dtw",
                  "-o", t.Path("c" + s + ".csv"), "--linkage", t.Path("z" + s + ".csv")})
            .exit_code,
        0);
  }
  EXPECT_EQ(ReadText(t.Path("z1.csv")), ReadText(t.Path("z2.csv")));
  EXPECT_EQ(ReadText(t.Path("c1.csv")), ReadText(t.Path("c2.csv")));
}

}  // namespace
}  // namespace pbdvr::testing
