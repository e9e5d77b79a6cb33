#include "pbdvr/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace pbdvr {
namespace {

std::atomic<int> g_default_threads{0};
// Threads now running items of some ParallelFor, the callers included: the budget that
// nested loops draw their helpers from.
std::atomic<int> g_running{0};
thread_local int t_depth = 0;  // > 0 while this thread runs an item

int HardwareThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

// Up to `wanted` helpers for a nested loop, among the threads the budget leaves idle.
std::size_t ReserveIdle(std::size_t wanted) {
  int running = g_running.load();
  for (;;) {
    const int idle = DefaultThreads() - running;
    const int take = static_cast<int>(std::min<std::size_t>(wanted, std::max(0, idle)));
    if (take == 0) return 0;
    if (g_running.compare_exchange_weak(running, running + take)) return take;
  }
}

// Marks the calling thread as running items for as long as it lives.
struct Running {
  explicit Running(bool count) : count_(count) {
    if (count_) ++g_running;
    ++t_depth;
  }
  ~Running() {
    --t_depth;
    if (count_) --g_running;
  }
  Running(const Running&) = delete;
  Running& operator=(const Running&) = delete;
  bool count_;
};

}  // namespace

void SetDefaultThreads(int threads) { g_default_threads = std::max(0, threads); }

int DefaultThreads() {
  const int t = g_default_threads.load();
  return t > 0 ? t : HardwareThreads();
}

void ParallelFor(std::size_t n, const std::function<void(std::size_t)>& fn, int threads) {
  if (n == 0) return;
  const int wanted = threads > 0 ? threads : DefaultThreads();
  const std::size_t extra = std::min<std::size_t>(n, std::max(1, wanted)) - 1;
  const bool nested = t_depth > 0;
  // A top-level loop takes the threads it asks for; a nested one only those left idle (none
  // when every allowed thread is busy: it then runs on its caller alone).
  const std::size_t helpers = nested ? ReserveIdle(extra) : extra;
  if (!nested) g_running += static_cast<int>(helpers);
  const Running caller(!nested);
  if (helpers == 0) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::size_t error_index = n;
  std::exception_ptr error;
  auto work = [&] {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (i < error_index) error_index = i, error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(helpers);
  for (std::size_t w = 0; w < helpers; ++w) {
    // A helper gives its place back as soon as no item is left, so that a nested loop still
    // running elsewhere can use it.
    pool.emplace_back([&] {
      t_depth = 1;
      work();
      t_depth = 0;
      --g_running;
    });
  }
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace pbdvr
