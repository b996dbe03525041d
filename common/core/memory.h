#pragma once
// How the process keeps its heap (glibc).
#include <climits>

#include <malloc.h>

namespace bonnet {

/// Keeps freed memory in the process: without it glibc returns every large buffer to the
/// kernel (an mmap / munmap per allocation above its threshold), and the page faults of
/// refilling them are paid again on every training batch and every flow step (a CHOLMOD
/// factorization allocates and frees its workspace each time; docs/design.md#threads). What
/// is freed is reused, not returned, so the peak stays where it was.
inline void keep_freed_memory() {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
}

}  // namespace bonnet
