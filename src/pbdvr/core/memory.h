#pragma once
// Large buffers and page faults. On this project's virtual machines a first touch of a 4 KB
// page costs about 7 us, so a 1,500 x 1,500 distance matrix (18 MB, 4,400 pages) spent more
// time in page faults than in being written. The kernel's transparent huge pages, in their
// usual "madvise" mode, back a range with 2 MB pages only when asked.

#include <cstddef>

namespace pbdvr {

// Asks for 2 MB pages over the 2 MB-aligned part of [data, data + bytes): call it on a fresh
// buffer before its first write (pages already touched stay small). A no-op for buffers under
// 4 MB, where it cannot cover a whole 2 MB page, and where the kernel does not support it.
void AdviseHugePages(void* data, std::size_t bytes);

// For a batch command that allocates and frees large buffers: keeps freed memory in the
// process (no trimming of the heap, no separate mapping per large block), so that the next
// buffer reuses pages already faulted in instead of faulting fresh ones. Call once at start-up.
void KeepFreedMemory();

}  // namespace pbdvr
