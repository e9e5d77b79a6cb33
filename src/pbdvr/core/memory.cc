#include "pbdvr/core/memory.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

namespace pbdvr {

void AdviseHugePages(void* data, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (data == nullptr || bytes < 2 * kHuge) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t last = (begin + bytes) & ~(kHuge - 1);
  if (last <= first) return;
  // Advice only: a kernel without THP (or with it off) returns an error, and nothing changes.
  (void)::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

void KeepFreedMemory() {
  // Blocks up to 32 MB (glibc's largest threshold) come from the heap: by default each block
  // over 128 KB-32 MB is mapped on its own and unmapped on free, so every large buffer faulted
  // its pages in afresh. The heap's top is never given back.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, -1);
  // The heap grown once by 64 MB and that part advised for 2 MB pages (what the tunable
  // glibc.malloc.hugetlb=1 does on every growth): the many mid-sized buffers of a large input
  // (a vector per demonstration) then fault 2 MB at a time. Address space only: a page costs
  // memory when first written. Should the heap not grow by brk, nothing is advised.
  constexpr int kPad = 64 << 20;
  auto* const before = static_cast<char*>(::sbrk(0));
  mallopt(M_TOP_PAD, kPad);
  // Volatile: a malloc whose block is never used may otherwise be left out by the compiler.
  void* volatile probe = std::malloc(16 << 20);  // more than any free chunk at start-up
  auto* const after = static_cast<char*>(::sbrk(0));
  if (before != reinterpret_cast<char*>(-1) && after > before) {
    AdviseHugePages(before, static_cast<std::size_t>(after - before));
  }
  std::free(probe);
  mallopt(M_TOP_PAD, 128 << 10);  // glibc's default for the growths after this one
}

}  // namespace pbdvr
