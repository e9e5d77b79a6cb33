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

const std::string kExampleMat =
    std::string(PBDVR_SOURCE_DIR) + "/datasets/arrays/example_demos.mat";

TEST(Plugins, LearnRunsWithoutThemImportStopsWithOneLine) {
  TempDir dir;
  const std::string demos = dir.Path("demos.csv");
  ASSERT_EQ(RunPbdvr({"synth", "ch4-exp4", "--seed", "1", "-o", demos}).exit_code, 0);
  TempDir empty;
  const ScopedEnv plugins("PBDVR_PLUGIN_DIR", empty.dir());
  const RunResult learn = RunPbdvr({"learn", demos, "-o", dir.Path("learned")});
  EXPECT_EQ(learn.exit_code, 0) << learn.err;
  EXPECT_TRUE(Exists(dir.Path("learned/trajectory_1.json")));
  // Reading a .mat file takes libmatio, in the arrays plugin.
  const RunResult import =
      RunPbdvr({"import", kExampleMat, "--units", "mm", "-o", dir.Path("arr.db")});
  ExpectOneLineError(import, 1, "cannot load the arrays plugin (libpbdvr_arrays.so)");
  EXPECT_NE(import.err.find(empty.dir()), std::string::npos) << import.err;
  EXPECT_FALSE(Exists(dir.Path("arr.db")));
}

// The plugins are looked up beside the program's real file, however it was started: a copy in
// DIR/bin run by its bare name from PATH reads DIR/lib/pbdvr (where a broken arrays plugin
// shows which file it took).
TEST(Plugins, AMovedProgramRunByNameLooksInItsOwnLibFolder) {
  TempDir dir;
  namespace fs = std::filesystem;
  fs::create_directories(dir.Path("bin"));
  fs::create_directories(dir.Path("lib/pbdvr"));
  fs::copy_file(PBDVR_BINARY, dir.Path("bin/pbdvr"));
  fs::copy_file(kExampleMat, dir.Path("demos.mat"));
  const std::string broken = dir.Path("lib/pbdvr/libpbdvr_arrays.so");
  WriteText(broken, "not a shared object\n");
  const std::string run = "cd '" + dir.dir() + "' && env -u PBDVR_PLUGIN_DIR PATH='" +
                          dir.Path("bin") + ":/usr/bin:/bin' pbdvr ";
  EXPECT_EQ(std::system((run + "--version >/dev/null 2>&1").c_str()), 0);
  const int import =
      std::system((run + "import demos.mat --units mm -o arr.db >/dev/null 2>err.txt").c_str());
  EXPECT_TRUE(WIFEXITED(import) && WEXITSTATUS(import) == 1) << import;
  const std::string err = ReadText(dir.Path("err.txt"));
  EXPECT_EQ(CountLines(err), 1) << err;
  EXPECT_NE(err.find("cannot load the arrays plugin " + broken + ": "), std::string::npos) << err;
  EXPECT_FALSE(Exists(dir.Path("arr.db")));
}

}  // namespace
}  // namespace pbdvr::testing
