#include "testing/temp_dir.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace pbdvr::testing {
namespace fs = std::filesystem;

TempDir::TempDir() {
  std::string tpl = (fs::temp_directory_path() / "pbdvr-test-XXXXXX").string();
  if (!::mkdtemp(tpl.data())) throw std::runtime_error("mkdtemp failed in " + tpl);
  dir_ = tpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

std::string SuiteTempPath(const std::string& suite, const std::string& name) {
  static std::mutex mutex;  // tests call this from parallel loops
  static std::map<std::string, std::unique_ptr<TempDir>> dirs;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& dir = dirs[suite];
  if (!dir) dir = std::make_unique<TempDir>();
  return dir->Path(name);
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool Exists(const std::string& path) { return fs::exists(path); }

std::vector<std::string> ListDir(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace pbdvr::testing
