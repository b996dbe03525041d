#pragma once
// How the process keeps its heap (glibc).
#include <climits>

#include <malloc.h>

namespace bonnet {

/// Keeps freed memory in the process: without it glibc returns every large buffer to the
/// kernel (an mmap / munmap per allocation above its threshold), and the page faults of
/// refilling them dominated a training epoch and a third of a 10k flow step (a CHOLMOD
/// factorization allocates and frees its workspace every time; docs/results.md, "Reconstruction
/// speed"). Peak memory is unchanged: what is freed is reused, not returned.
inline void keep_freed_memory() {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
}

}  // namespace bonnet
