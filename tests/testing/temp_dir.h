#pragma once
// Scratch folders and file helpers for every test: each test's files live in a fresh folder
// that it owns, so that tests never share a name in /tmp, never depend on what an earlier run
// left behind, and never read outside the repository and their own folder.

#include <string>
#include <vector>

namespace pbdvr::testing {

// A fresh empty folder under the system temp dir (mkdtemp), removed with its contents on
// destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};

// `name` in a folder of its own for `suite` (one TempDir per suite and process, removed at exit),
// for suites whose tests share files or that name their files per test.
std::string SuiteTempPath(const std::string& suite, const std::string& name);

void WriteText(const std::string& path, const std::string& text);
// The bytes of a file (empty when it cannot be read).
std::string ReadText(const std::string& path);
bool Exists(const std::string& path);
// Files in `dir` (names only, sorted), to check that a failed command left nothing behind.
std::vector<std::string> ListDir(const std::string& dir);

}  // namespace pbdvr::testing
