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

// The number of lines of `text` (its '\n' count).
int CountLines(const std::string& text);

// A refused run, as every command refuses: exit `code`, and one line on stderr, "pbdvr: ...",
// that contains `needle` (any line, when `needle` is empty).
void ExpectOneLineError(const RunResult& r, int code, const std::string& needle);

}  // namespace pbdvr::testing
