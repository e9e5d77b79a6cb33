#include "pbdvr/core/plugin.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

#include "pbdvr/build_paths.h"
#include "pbdvr/core/error.h"

namespace pbdvr {
namespace {

namespace fs = std::filesystem;

// The folder of the executable or shared object this function was linked into.
fs::path ImageFolder() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&ImageFolder), &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  const fs::path image = fs::canonical(info.dli_fname, ec);
  return ec ? fs::path() : image.parent_path();
}

std::vector<fs::path> SearchFolders() {
  if (const char* dir = std::getenv("PBDVR_PLUGIN_DIR"); dir && *dir) return {fs::path(dir)};
  std::vector<fs::path> folders;
  if (const fs::path image = ImageFolder(); !image.empty()) {
    folders.push_back(image.parent_path() / "lib" / "pbdvr");
    folders.push_back(image);
  }
  folders.emplace_back(kBuildPluginDir);
  return folders;
}

}  // namespace

std::string PluginSearchPath() {
  std::string out;
  for (const fs::path& f : SearchFolders()) out.append(out.empty() ? "" : ":").append(f.string());
  return out;
}

const void* LoadPlugin(std::string_view name, int abi_version) {
  // dlopen and dlsym are thread-safe; the lock keeps the error text with its call.
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  const std::string file = fmt::format("libpbdvr_{}.so", name);
  std::string reason = "not found";
  for (const fs::path& folder : SearchFolders()) {
    const fs::path path = folder / file;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) continue;
    // RTLD_LOCAL: the plugin's libraries do not join the symbols the rest of pbdvr resolves
    // against. Never closed: its tables are used until exit.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      reason = dlerror();
      continue;
    }
    const std::string entry = fmt::format("pbdvr_plugin_{}", name);
    auto* get = reinterpret_cast<const void* (*)(int)>(dlsym(handle, entry.c_str()));
    if (!get) Fail("plugin {}: no {} in it (not a pbdvr plugin)", path.string(), entry);
    if (const void* api = get(abi_version)) return api;
    Fail("plugin {} was built from other sources than this pbdvr (interface {} asked); rebuild",
         path.string(), abi_version);
  }
  Fail("cannot load the {} plugin ({}): {}; searched {} (PBDVR_PLUGIN_DIR overrides)", name, file,
       reason, PluginSearchPath());
}

}  // namespace pbdvr
