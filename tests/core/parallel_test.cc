#include "pbdvr/core/parallel.h"

#include <atomic>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace pbdvr {
namespace {

TEST(ParallelFor, EveryIndexRunsExactlyOnceForAnyThreadCount) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<int> hits(1000, 0);
    ParallelFor(hits.size(), [&](std::size_t i) { hits[i] += 1; }, threads);
    for (int h : hits) ASSERT_EQ(h, 1) << threads << " threads";
  }
}

TEST(ParallelFor, SameSlotsSameValuesAsSerial) {
  auto run = [](int threads) {
    std::vector<double> out(257);
    ParallelFor(out.size(), [&](std::size_t i) { out[i] = static_cast<double>(i * i) / 7.0; },
                threads);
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

TEST(ParallelFor, NestedLoopsRunSeriallyInsideWorkers) {
  std::atomic<int> total{0};
  ParallelFor(
      4, [&](std::size_t) { ParallelFor(10, [&](std::size_t) { total += 1; }, 4); }, 2);
  EXPECT_EQ(total.load(), 40);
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
