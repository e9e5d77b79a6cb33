// LoadPlugin: finds a plugin where it is told, calls through its table, and refuses a missing
// plugin, one built for another interface, and a file that is not a shared object, each with
// one line naming the file.

#include "pbdvr/core/plugin.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "pbdvr/build_paths.h"
#include "pbdvr/core/error.h"
#include "plugin_test_api.h"
#include "testing/scoped_env.h"
#include "testing/temp_dir.h"

namespace pbdvr::testing {
namespace {

std::string LoadError(std::string_view name, int abi) {
  try {
    LoadPlugin(name, abi);
  } catch (const Error& e) {
    return e.what();
  }
  return "(loaded)";
}

TEST(Plugin, LoadsFromPbdvrPluginDirAndCallsThroughItsTable) {
  const ScopedEnv dir("PBDVR_PLUGIN_DIR", PBDVR_TEST_PLUGIN_DIR);
  const auto* api = static_cast<const CoreTestApi*>(LoadPlugin("coretest", CoreTestApi::kAbi));
  ASSERT_NE(api, nullptr);
  EXPECT_EQ(api->twice(21), 42);
  // Loaded once: the same table again.
  EXPECT_EQ(LoadPlugin("coretest", CoreTestApi::kAbi), api);
  EXPECT_EQ(PluginSearchPath(), PBDVR_TEST_PLUGIN_DIR);
}

TEST(Plugin, AnotherInterfaceVersionIsRefused) {
  const ScopedEnv dir("PBDVR_PLUGIN_DIR", PBDVR_TEST_PLUGIN_DIR);
  const std::string e = LoadError("coretest", CoreTestApi::kAbi + 1);
  EXPECT_NE(e.find("libpbdvr_coretest.so was built from other sources"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(Plugin, AMissingPluginNamesTheFileAndTheFoldersSearched) {
  TempDir empty;
  const ScopedEnv dir("PBDVR_PLUGIN_DIR", empty.dir());
  const std::string e = LoadError("nosuch", 1);
  EXPECT_NE(e.find("cannot load the nosuch plugin (libpbdvr_nosuch.so): not found"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find(empty.dir()), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(Plugin, AFileThatIsNotASharedObjectGivesTheLoadersReason) {
  TempDir dir_files;
  WriteText(dir_files.Path("libpbdvr_broken.so"), "not an ELF file\n");
  const ScopedEnv dir("PBDVR_PLUGIN_DIR", dir_files.dir());
  const std::string e = LoadError("broken", 1);
  EXPECT_NE(e.find("cannot load the broken plugin " + dir_files.Path("libpbdvr_broken.so") + ": "),
            std::string::npos)
      << e;
  EXPECT_EQ(e.find("not found"), std::string::npos) << e;  // dlopen's reason instead
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(Plugin, WithoutTheVariableTheBinarysLibFolderComesFirst) {
  ::unsetenv("PBDVR_PLUGIN_DIR");
  const std::string path = PluginSearchPath();
  EXPECT_NE(path.find("/lib/pbdvr:"), std::string::npos) << path;
  EXPECT_EQ(path.substr(path.rfind(':') + 1), kBuildPluginDir) << path;
}

}  // namespace
}  // namespace pbdvr::testing
