#include "pbdvr/core/progress.h"

#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

namespace pbdvr {

bool Progress::Enabled() {
  static const bool enabled = ::isatty(STDERR_FILENO) == 1;
  return enabled;
}

Progress::Progress(std::string label, size_t total)
    : label_(std::move(label)), total_(total), enabled_(Enabled()) {
  start_ = last_draw_ = std::chrono::steady_clock::now();
  Draw(true);
}

Progress::~Progress() {
  if (!enabled_) return;
  done_ = total_;
  Draw(true);
  std::fputc('\n', stderr);
}

void Progress::Tick(size_t n) { Set(done_ + n, detail_); }

void Progress::Set(size_t done, std::string detail) {
  done_ = done;
  detail_ = std::move(detail);
  Draw(false);
}

void Progress::Draw(bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const double secs = std::chrono::duration<double>(now - start_).count();
  const double frac = total_ ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
  const int width = 24;
  const int filled = static_cast<int>(frac * width);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(width, '.');
  fmt::print(stderr, "\r\033[K{} [{}] {}/{} {:.1f}s {}", label_, bar, done_, total_, secs, detail_);
  std::fflush(stderr);
}

void Warn(const std::string& message) { fmt::print(stderr, "pbdvr: warning: {}\n", message); }
void Note(const std::string& message) { fmt::print(stderr, "pbdvr: {}\n", message); }

}  // namespace pbdvr
