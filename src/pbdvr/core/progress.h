#pragma once
// Progress on a terminal: a single status line on stderr, redrawn at most ten times a second,
// and nothing at all when stderr is not a terminal (logs and CI stay clean).

#include <chrono>
#include <cstddef>
#include <string>

namespace pbdvr {

class Progress {
 public:
  Progress(std::string label, size_t total);
  ~Progress();  // finishes the line
  void Tick(size_t n = 1);
  void Set(size_t done, std::string detail = {});
  static bool Enabled();

 private:
  void Draw(bool force);
  std::string label_, detail_;
  size_t total_, done_ = 0;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

// One-line warnings and notes on stderr ("pbdvr: warning: ...").
void Warn(const std::string& message);
void Note(const std::string& message);

}  // namespace pbdvr
