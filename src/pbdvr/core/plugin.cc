#include "pbdvr/core/plugin.h"

#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

#include "pbdvr/build_paths.h"
#include "pbdvr/core/error.h"

namespace pbdvr {
namespace {

namespace fs = std::filesystem;

// The folder of the executable or shared object this function was linked into. For the
// executable the loader knows only argv[0] (a bare "pbdvr" found on PATH, or a symlink), so
// the kernel's /proc/self/exe names it instead.
fs::path ImageFolder() {
  Dl_info info{};
  link_map* map = nullptr;
  if (dladdr1(reinterpret_cast<const void*>(&ImageFolder), &info, reinterpret_cast<void**>(&map),
              RTLD_DL_LINKMAP) == 0 ||
      map == nullptr) {
    return {};
  }
  std::error_code ec;
  const bool executable = map->l_name == nullptr || map->l_name[0] == '\0';
  const fs::path image =
      executable ? fs::read_symlink("/proc/self/exe", ec) : fs::canonical(map->l_name, ec);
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
  for (const fs::path& folder : SearchFolders()) {
    const fs::path path = folder / file;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) continue;
    // The first folder that holds the file decides: a broken or stale plugin there is an
    // error, not a reason to load another build's. RTLD_LOCAL: the plugin's libraries do not
    // join the symbols the rest of pbdvr resolves against. Never closed: its tables are used
    // until exit.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) Fail("cannot load the {} plugin {}: {}", name, path.string(), dlerror());
    const std::string entry = fmt::format("pbdvr_plugin_{}", name);
    auto* get = reinterpret_cast<const void* (*)(int)>(dlsym(handle, entry.c_str()));
    if (!get) Fail("plugin {}: no {} in it (not a pbdvr plugin)", path.string(), entry);
    if (const void* api = get(abi_version)) return api;
    Fail("plugin {} was built from other sources than this pbdvr (interface {} asked); rebuild",
         path.string(), abi_version);
  }
  Fail("cannot load the {} plugin ({}): not found; searched {} (PBDVR_PLUGIN_DIR overrides)", name,
       file, PluginSearchPath());
}

}  // namespace pbdvr
