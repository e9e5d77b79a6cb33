#pragma once
// Dependencies that bring many shared libraries load only when a command uses them.
//
// Debian's libmatio (HDF5, curl, GnuTLS, Kerberos), FCL and OMPL (octomap, ODE, Boost) and
// urdfdom bring about 50 shared libraries. Linked into pbdvr, every process mapped and
// relocated all of them before main(): 45 ms of each command on the 2-core machine, more than
// `pbdvr cluster` needs for the eq. 4.1 matrix of 1,500 demos. So the code that calls such a
// library is a plugin, libpbdvr_<name>.so, which links it; pbdvr calls it through a table of plain
// functions (`Api` below) and loads it the first time it is asked.
//
// A plugin holds no pbdvr library code (so no second copy of pbdvr's state): it takes and gives
// standard types, catches its library's exceptions, and reports failures as strings that the
// caller turns into pbdvr errors.

#include <string>
#include <string_view>

namespace pbdvr {

// Loads libpbdvr_<name>.so once per process and returns what its entry point
//   extern "C" const void* pbdvr_plugin_<name>(int abi_version)
// returns (nullptr: built from other headers, an error). Looks in $PBDVR_PLUGIN_DIR when set,
// else in <folder of the binary holding this code>/../lib/pbdvr (build/bin/pbdvr ->
// build/lib/pbdvr), beside that binary (an installed Python package), and in the build tree
// this code was compiled in; the first folder holding the file is used. Fails with one line
// naming the plugin and the loader's reason.
const void* LoadPlugin(std::string_view name, int abi_version);

// The folders LoadPlugin searches, in order (for messages and tests).
std::string PluginSearchPath();

// The table of plugin `Api` (which declares `static constexpr const char* kName` and
// `static constexpr int kAbi`), loaded on first use; thread-safe.
template <typename Api>
const Api& Plugin() {
  static const Api* api = static_cast<const Api*>(LoadPlugin(Api::kName, Api::kAbi));
  return *api;
}

}  // namespace pbdvr

// Defines a plugin's entry point in its one .cc file: PBDVR_PLUGIN_ENTRY(fcl, FclApi, table).
#define PBDVR_PLUGIN_ENTRY(name, Api, table)                                                   \
  extern "C" __attribute__((visibility("default"))) const void* pbdvr_plugin_##name(int abi) { \
    return abi == Api::kAbi ? static_cast<const void*>(&(table)) : nullptr;                    \
  }
