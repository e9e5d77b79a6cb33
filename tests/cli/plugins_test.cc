// The heavy dependencies are plugins (pbdvr/core/plugin.h): the program links none of them, a
// command that does not need one runs without it, and one that needs a missing plugin stops
// with one line and writes nothing.

#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

// PBDVR_PLUGIN_DIR for the pbdvr runs of one test (they inherit the environment).
class PluginDir {
 public:
  explicit PluginDir(const std::string& dir) { ::setenv("PBDVR_PLUGIN_DIR", dir.c_str(), 1); }
  ~PluginDir() { ::unsetenv("PBDVR_PLUGIN_DIR"); }
};

std::string Command(const std::string& command) {
  std::string out;
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  ::pclose(p);
  return out;
}

TEST(Plugins, TheProgramNeedsNoneOfThePluginLibraries) {
  const std::string dynamic = Command("readelf -d '" PBDVR_BINARY "'");
  ASSERT_NE(dynamic.find("(NEEDED)"), std::string::npos) << dynamic;
  for (const char* lib : {"libmatio", "libhdf5", "libzip", "libfcl", "libccd", "libompl",
                          "liburdfdom", "libopencv", "libtbb"}) {
    EXPECT_EQ(dynamic.find(lib), std::string::npos) << lib << " in\n" << dynamic;
  }
}

TEST(Plugins, ClusterRunsWithoutThemLearnStopsWithOneLine) {
  TempDir dir;
  const std::string demos = dir.Path("demos.csv");
  ASSERT_EQ(RunPbdvr({"synth", "ch4-exp4", "--seed", "1", "-o", demos}).exit_code, 0);
  TempDir empty;
  const PluginDir plugins(empty.dir());
  const RunResult cluster = RunPbdvr({"cluster", demos, "-o", dir.Path("clusters.csv")});
  EXPECT_EQ(cluster.exit_code, 0) << cluster.err;
  EXPECT_TRUE(Exists(dir.Path("clusters.csv")));
  // learn computes spectra: OpenCV's DFT is in the opencv plugin.
  const RunResult learn = RunPbdvr({"learn", demos, "-o", dir.Path("learned")});
  ExpectOneLineError(learn, 1, "cannot load the opencv plugin (libpbdvr_opencv.so)");
  EXPECT_NE(learn.err.find(empty.dir()), std::string::npos) << learn.err;
  EXPECT_FALSE(Exists(dir.Path("learned")));
}

}  // namespace
}  // namespace pbdvr::testing
