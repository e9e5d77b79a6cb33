#pragma once
// Scratch files for the session tests: one folder per suite and process, so that suites in the
// same test binary never share a file name.

#include <unistd.h>

#include <filesystem>
#include <string>

namespace pbdvr::session::testing {

inline std::string SuiteTempPath(const std::string& suite, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("pbdvr-" + suite + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

}  // namespace pbdvr::session::testing
