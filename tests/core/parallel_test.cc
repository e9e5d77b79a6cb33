#include "pbdvr/core/parallel.h"

#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace pbdvr {
namespace {

TEST(ParallelFor, EveryIndexRunsExactlyOnceForAnyThreadCount) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<int> hits(1000, 0);
    ParallelFor(
        hits.size(), [&](std::size_t i) { hits[i] += 1; }, threads);
    for (int h : hits) ASSERT_EQ(h, 1) << threads << " threads";
  }
}

TEST(ParallelFor, SameSlotsSameValuesAsSerial) {
  auto run = [](int threads) {
    std::vector<double> out(257);
    ParallelFor(
        out.size(), [&](std::size_t i) { out[i] = static_cast<double>(i * i) / 7.0; }, threads);
    return out;
  };
  EXPECT_EQ(run(1), run(4));
}

TEST(ParallelFor, RethrowsTheLowestFailingIndex) {
  try {
    ParallelFor(
        100,
        [](std::size_t i) {
          if (i == 17 || i == 60) throw std::runtime_error("item " + std::to_string(i));
        },
        4);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 17");
  }
}

TEST(ParallelFor, NestedLoopsRunEveryItemOnce) {
  std::atomic<int> total{0};
  ParallelFor(
      4,
      [&](std::size_t) {
        ParallelFor(
            10, [&](std::size_t) { total += 1; }, 4);
      },
      2);
  EXPECT_EQ(total.load(), 40);
}

// Waits until `count` threads have arrived (false after 20 s: they never will).
bool MeetAt(std::atomic<int>& arrived, int count) {
  ++arrived;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (arrived.load() < count) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::yield();
  }
  return true;
}

TEST(ParallelFor, NestedLoopUsesAThreadTheOuterLoopLeavesIdle) {
  SetDefaultThreads(2);
  // The outer loop has one item, so one of the two allowed threads is idle: the inner loop
  // gets it, and its two items can meet.
  std::atomic<int> arrived{0};
  std::atomic<int> met{0};
  ParallelFor(1, [&](std::size_t) {
    ParallelFor(2, [&](std::size_t) { met += MeetAt(arrived, 2) ? 1 : 0; });
  });
  SetDefaultThreads(0);
  EXPECT_EQ(met.load(), 2);
}

TEST(ParallelFor, NeverMoreThreadsThanTheBudget) {
  SetDefaultThreads(3);
  std::atomic<int> now{0}, peak{0};
  ParallelFor(6, [&](std::size_t) {
    ParallelFor(40, [&](std::size_t) {
      const int n = ++now;
      int p = peak.load();
      while (n > p && !peak.compare_exchange_weak(p, n)) {
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      --now;
    });
  });
  SetDefaultThreads(0);
  EXPECT_LE(peak.load(), 3);
  EXPECT_GE(peak.load(), 1);
}

// A caller whose own items are done lends its place while it waits for its helpers: here the
// outer loop's caller finishes item 0 once item 1 has started, and the nested loop of item 1,
// on the helper,
// then gets a second thread (before, it ran alone on one core while the caller sat waiting).
TEST(ParallelFor, AWaitingCallerLendsItsPlaceToANestedLoop) {
  SetDefaultThreads(2);
  bool concurrent = false;
  std::atomic<bool> item1_started{false};
  ParallelFor(2, [&](std::size_t item) {
    if (item == 0) {  // so that item 1 is the helper's, then this caller has nothing left
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
      while (!item1_started.load() && std::chrono::steady_clock::now() < until) {
        std::this_thread::yield();
      }
      return;
    }
    item1_started = true;
    // The caller gives its place back a moment after item 0: try until a nested loop gets it
    // (each try waits at most 1 s for its two items to meet: time enough on a loaded machine).
    for (int attempt = 0; attempt < 20 && !concurrent; ++attempt) {
      std::atomic<int> started{0}, finished{0};
      std::atomic<bool> met{false};
      ParallelFor(2, [&](std::size_t) {
        ++started;
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
        while (started.load() < 2 && std::chrono::steady_clock::now() < until) {
          std::this_thread::yield();
        }
        if (started.load() == 2 && finished.load() == 0) met = true;  // both inside at once
        ++finished;
      });
      concurrent = met.load();
    }
  });
  SetDefaultThreads(0);
  EXPECT_TRUE(concurrent);
}

// The ids of this process's threads now, helpers included.
std::set<pid_t> ThreadsOfThisProcess() {
  std::set<pid_t> ids;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/task")) {
    ids.insert(static_cast<pid_t>(std::stol(entry.path().filename().string())));
  }
  return ids;
}

TEST(ParallelFor, HelpersAreReusedByTheNextLoops) {
  ParallelFor(
      3, [](std::size_t) {}, 3);
  const std::set<pid_t> after_first = ThreadsOfThisProcess();
  std::vector<pid_t> ran_on(50 * 3);
  for (std::size_t loop = 0; loop < 50; ++loop) {
    ParallelFor(
        3, [&](std::size_t i) { ran_on[loop * 3 + i] = ::gettid(); }, 3);
  }
  // Every item ran on a thread that existed after the first loop: none was started since.
  for (const pid_t id : ran_on) EXPECT_EQ(after_first.count(id), 1u) << id;
  EXPECT_EQ(ThreadsOfThisProcess(), after_first);
}

// Whether `check` holds in a forked child (its only thread the one that forked).
bool HoldsInAForkedChild(const std::function<bool()>& check) {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(check() ? 0 : 1);
  int status = 0;
  return pid > 0 && ::waitpid(pid, &status, 0) == pid && WIFEXITED(status) &&
         WEXITSTATUS(status) == 0;
}

TEST(ParallelFor, WorksInAForkedChild) {
  ParallelFor(
      4, [](std::size_t) {}, 2);  // helpers exist in the parent, not in the child
  EXPECT_TRUE(HoldsInAForkedChild([] {
    std::vector<int> out(8);
    ParallelFor(
        8, [&](std::size_t i) { out[i] = static_cast<int>(i); }, 2);
    return out == std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7};
  }));
}

// A Slurm job or `taskset -c 0` gets the cores it was given, not the machine's.
TEST(ParallelFor, DefaultIsTheCoresThisProcessMayUse) {
  SetDefaultThreads(0);
  cpu_set_t set;
  ASSERT_EQ(::sched_getaffinity(0, sizeof(set), &set), 0);
  EXPECT_EQ(DefaultThreads(), CPU_COUNT(&set));
  EXPECT_TRUE(HoldsInAForkedChild([&] {
    cpu_set_t one;
    CPU_ZERO(&one);
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
      if (CPU_ISSET(cpu, &set)) {
        CPU_SET(cpu, &one);
        break;
      }
    }
    return ::sched_setaffinity(0, sizeof(one), &one) == 0 && DefaultThreads() == 1;
  }));
}

TEST(ParallelFor, DefaultThreadsIsAtLeastOne) {
  SetDefaultThreads(0);
  EXPECT_GE(DefaultThreads(), 1);
  SetDefaultThreads(3);
  EXPECT_EQ(DefaultThreads(), 3);
  SetDefaultThreads(0);
}

}  // namespace
}  // namespace pbdvr
