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
thread_local bool t_inside_worker = false;

int HardwareThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

}  // namespace

void SetDefaultThreads(int threads) { g_default_threads = std::max(0, threads); }

int DefaultThreads() {
  const int t = g_default_threads.load();
  return t > 0 ? t : HardwareThreads();
}

void ParallelFor(std::size_t n, const std::function<void(std::size_t)>& fn, int threads) {
  if (n == 0) return;
  const int wanted = threads > 0 ? threads : DefaultThreads();
  const std::size_t workers = t_inside_worker ? 1 : std::min<std::size_t>(n, wanted);
  if (workers <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::size_t error_index = n;
  std::exception_ptr error;
  auto work = [&] {
    t_inside_worker = true;
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (i < error_index) error_index = i, error = std::current_exception();
      }
    }
    t_inside_worker = false;
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace pbdvr
