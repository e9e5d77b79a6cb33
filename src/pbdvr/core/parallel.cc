#include "pbdvr/core/parallel.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

namespace pbdvr {
namespace {

std::atomic<int> g_default_threads{0};
// Threads now running items of some ParallelFor, the callers included: the budget that
// nested loops draw their helpers from.
std::atomic<int> g_running{0};
thread_local int t_depth = 0;  // > 0 while this thread runs an item

// The cores this process may run on: a Slurm job's or taskset's share, not the machine's. One
// system call (std::thread::hardware_concurrency() reads a file in /sys: 90 times in a learn
// of ch4-exp4).
int HardwareThreads() {
  cpu_set_t set;
  if (::sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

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

// One ParallelFor's items, shared by its caller and its helpers.
class Loop {
 public:
  Loop(std::size_t n, const std::function<void(std::size_t)>& fn, std::size_t helpers)
      : n_(n), fn_(fn), helpers_left_(helpers) {}

  // Runs items until none is left; an item's exception is kept, the lowest index's.
  void Work() {
    for (std::size_t i = next_++; i < n_; i = next_++) {
      try {
        fn_(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (i < error_index_) error_index_ = i, error_ = std::current_exception();
      }
    }
  }

  // A helper is done with this loop (and will not touch it again).
  void HelperDone() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (--helpers_left_ == 0) done_.notify_one();
  }

  // The caller waits for its helpers.
  void Wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return helpers_left_ == 0; });
  }

  // Then rethrows the first failure, if any.
  void Rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  const std::size_t n_;
  const std::function<void(std::size_t)>& fn_;
  std::atomic<std::size_t> next_{0};
  std::mutex mutex_;
  std::condition_variable done_;
  std::size_t helpers_left_;
  std::size_t error_index_ = n_;
  std::exception_ptr error_;
};

// Helper threads, started when a loop needs more than are waiting and kept for the process's
// life: starting and joining threads for each loop took 14 thread starts in a learn of
// ch4-exp4. Never destroyed (a helper may be waiting on it at exit).
class Helpers {
 public:
  static Helpers& Get() {
    static const bool started = [] {
      instance_ = new Helpers;
      // A forked child has only the forking thread: it starts helpers of its own.
      ::pthread_atfork(nullptr, nullptr, [] { instance_ = new Helpers; });
      return true;
    }();
    (void)started;
    return *instance_;
  }

  // Gives `loop` to `count` helpers, starting those that are missing.
  void Run(Loop* loop, std::size_t count) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t k = 0; k < count; ++k) queue_.push_back(loop);
    while (waiting_ < queue_.size()) {
      ++waiting_;  // counted from now, so that the next Run does not start one more for it
      std::thread([this] { Serve(); }).detach();
    }
    for (std::size_t k = 0; k < count; ++k) wake_.notify_one();
  }

 private:
  void Serve() {
    for (;;) {
      Loop* loop = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return !queue_.empty(); });
        loop = queue_.front();
        queue_.pop_front();
        --waiting_;
      }
      t_depth = 1;
      loop->Work();
      t_depth = 0;
      // The place in the budget is given back as soon as no item is left, so that a nested
      // loop still running elsewhere can use it; and this helper counts as waiting before its
      // loop's caller can return, so that the caller's next loop starts no thread for it.
      --g_running;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++waiting_;
      }
      loop->HelperDone();
    }
  }

  static inline Helpers* instance_ = nullptr;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Loop*> queue_;
  std::size_t waiting_ = 0;  // helpers waiting for a loop, or started and about to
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
  Loop loop(n, fn, helpers);
  Helpers::Get().Run(&loop, helpers);
  loop.Work();
  // Waiting for its helpers, the caller runs no item: a nested loop elsewhere may use its place
  // meanwhile (in a learn of ch4-exp4, one of the two cores sat idle for 4 of its 20 ms while
  // one cluster's HMM restarts ran one after the other). It takes the place back without
  // waiting for it to be free: a caller may hold a lock that the place's new holder waits for.
  --g_running;
  loop.Wait();
  ++g_running;
  loop.Rethrow();
}

}  // namespace pbdvr
