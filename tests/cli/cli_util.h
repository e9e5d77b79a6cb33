#pragma once
// Runs the built pbdvr binary for end-to-end tests.

#include <string>
#include <vector>

namespace pbdvr::testing {

struct RunResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs `pbdvr ARGS...` (no shell: arguments are passed as they are) with stdin from /dev/null.
RunResult RunPbdvr(const std::vector<std::string>& args);

// A fresh empty folder under the system temp dir, removed with its contents on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};

void WriteText(const std::string& path, const std::string& text);
std::string ReadText(const std::string& path);
bool Exists(const std::string& path);
// Files in `dir` (names only, sorted), to check that a failed command left nothing behind.
std::vector<std::string> ListDir(const std::string& dir);

}  // namespace pbdvr::testing
