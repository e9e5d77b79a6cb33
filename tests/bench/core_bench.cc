// The parallel loop's own cost: a loop of two trivial items, over and over (the helpers are kept
// between loops), and nested loops whose outer caller finishes first (it lends its place).

#include <benchmark/benchmark.h>

#include <atomic>
#include <cstddef>

#include "pbdvr/core/parallel.h"

namespace {

using pbdvr::ParallelFor;

void BM_ParallelForTwoItems(benchmark::State& state) {
  std::atomic<std::size_t> sum{0};
  for (auto _ : state) {
    ParallelFor(
        2, [&](std::size_t i) { sum += i; }, 2);
  }
  benchmark::DoNotOptimize(sum.load());
}
BENCHMARK(BM_ParallelForTwoItems)->UseRealTime();

// Three outer items of unequal work on two threads, each a nested loop of 8 items.
void BM_ParallelForNestedUneven(benchmark::State& state) {
  std::atomic<std::size_t> sum{0};
  for (auto _ : state) {
    ParallelFor(
        3,
        [&](std::size_t outer) {
          ParallelFor(8, [&](std::size_t inner) {
            std::size_t s = 0;
            for (std::size_t k = 0; k < (outer + 1) * 20000; ++k) s += k ^ inner;
            sum += s;
          });
        },
        2);
  }
  benchmark::DoNotOptimize(sum.load());
}
BENCHMARK(BM_ParallelForNestedUneven)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
