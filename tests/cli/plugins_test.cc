// The heavy dependencies are plugins (pbdvr/core/plugin.h): the program links none of them, a
// command that does not need one runs without it, and one that needs a missing plugin stops
// with one line and writes nothing.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <sys/wait.h>

#include <gtest/gtest.h>

#include "cli_util.h"
#include "testing/scoped_env.h"

namespace pbdvr::testing {
namespace {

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
  const ScopedEnv plugins("PBDVR_PLUGIN_DIR", empty.dir());
  const RunResult cluster = RunPbdvr({"cluster", demos, "-o", dir.Path("clusters.csv")});
  EXPECT_EQ(cluster.exit_code, 0) << cluster.err;
  EXPECT_TRUE(Exists(dir.Path("clusters.csv")));
  // learn computes spectra: OpenCV's DFT is in the opencv plugin.
  const RunResult learn = RunPbdvr({"learn", demos, "-o", dir.Path("learned")});
  ExpectOneLineError(learn, 1, "cannot load the opencv plugin (libpbdvr_opencv.so)");
  EXPECT_NE(learn.err.find(empty.dir()), std::string::npos) << learn.err;
  EXPECT_FALSE(Exists(dir.Path("learned")));
}

// The plugins are looked up beside the program's real file, however it was started: a copy in
// DIR/bin run by its bare name from PATH reads DIR/lib/pbdvr (where a broken opencv plugin
// shows which file it took).
TEST(Plugins, AMovedProgramRunByNameLooksInItsOwnLibFolder) {
  TempDir dir;
  namespace fs = std::filesystem;
  fs::create_directories(dir.Path("bin"));
  fs::create_directories(dir.Path("lib/pbdvr"));
  fs::copy_file(PBDVR_BINARY, dir.Path("bin/pbdvr"));
  const std::string broken = dir.Path("lib/pbdvr/libpbdvr_opencv.so");
  WriteText(broken, "not a shared object\n");
  const std::string demos = dir.Path("demos.csv");
  ASSERT_EQ(RunPbdvr({"synth", "ch4-exp4", "--seed", "1", "-o", demos}).exit_code, 0);
  const std::string run = "cd '" + dir.dir() + "' && env -u PBDVR_PLUGIN_DIR PATH='" +
                          dir.Path("bin") + ":/usr/bin:/bin' pbdvr ";
  EXPECT_EQ(std::system((run + "cluster demos.csv -o c.csv >/dev/null 2>&1").c_str()), 0);
  const int learn = std::system((run + "learn demos.csv -o learned >/dev/null 2>err.txt").c_str());
  EXPECT_TRUE(WIFEXITED(learn) && WEXITSTATUS(learn) == 1) << learn;
  const std::string err = ReadText(dir.Path("err.txt"));
  EXPECT_EQ(CountLines(err), 1) << err;
  EXPECT_NE(err.find("cannot load the opencv plugin " + broken + ": "), std::string::npos) << err;
  EXPECT_FALSE(Exists(dir.Path("learned")));
}

}  // namespace
}  // namespace pbdvr::testing
