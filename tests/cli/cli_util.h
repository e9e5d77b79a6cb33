#pragma once
// Runs the built pbdvr binary for end-to-end tests.

#include <string>
#include <vector>

#include "testing/temp_dir.h"  // TempDir, WriteText, ReadText, Exists, ListDir

namespace pbdvr::testing {

struct RunResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs `pbdvr ARGS...` (no shell: arguments are passed as they are) with stdin from /dev/null.
RunResult RunPbdvr(const std::vector<std::string>& args);

}  // namespace pbdvr::testing
