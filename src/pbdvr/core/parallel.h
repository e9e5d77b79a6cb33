#pragma once
// Data-parallel loops over the cores the user allows (`pbdvr --threads N`, default all).
// Why a small pool of std::threads (started on first need, then kept) and not OpenMP or oneTBB:
// every parallel stage here is "n independent items, each written to its own slot", which needs
// no scheduler, keeps results byte-identical for any thread count (no reductions in thread
// order), and adds no dependency the sanitizer builds would have to match. Nested loops are the
// common case (the report's chapters run stages that are parallel themselves): a thread budget
// shared by all loops lets an inner loop use the threads an outer one no longer needs, without
// ever running more than the allowed number at once.

#include <cstddef>
#include <functional>

namespace pbdvr {

// The thread count ParallelFor uses when given 0. 0 here means every hardware thread.
void SetDefaultThreads(int threads);
int DefaultThreads();  // always >= 1

// Runs fn(i) once for every i in [0, n), on up to `threads` threads (0: DefaultThreads()).
// fn must write only to slots of its own index, so the outcome never depends on the thread
// count or order. A ParallelFor inside another one (nested) gets only the threads of the
// DefaultThreads() budget that are idle at that moment, possibly none (it then runs on its
// caller alone). A caller whose items are all taken lends its place while it waits for its
// helpers, and takes it back at once when they are done: should a nested loop elsewhere have
// used it meanwhile, one thread more than the budget runs until one of them finishes (taking
// it back never waits, so that a caller holding a lock cannot deadlock). Otherwise never more
// than DefaultThreads() threads run items at once, unless a top-level call asks for more
// explicitly. If any call throws, the exception of the lowest failing index is rethrown after
// all workers stop (the serial path stops at the first).
void ParallelFor(std::size_t n, const std::function<void(std::size_t)>& fn, int threads = 0);

}  // namespace pbdvr
