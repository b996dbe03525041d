#pragma once
// How many worker threads a stage takes (docs/design.md#threads).
#include <algorithm>
#include <cstdlib>

#include <sched.h>

namespace bonnet {

/// `requested` when positive, else OMP_NUM_THREADS when set (the caller's way of saying that
/// stages run side by side), else every CPU this process may run on (its affinity mask: a
/// Slurm job's allocation). At least 1.
inline int available_threads(int requested) {
  int n = requested;
  if (n <= 0) {
    const char* omp = std::getenv("OMP_NUM_THREADS");
    n = omp ? std::atoi(omp) : 0;
  }
  if (n <= 0) {
    cpu_set_t cpus;
    n = sched_getaffinity(0, sizeof(cpus), &cpus) == 0 ? CPU_COUNT(&cpus) : 1;
  }
  return std::max(1, n);
}

}  // namespace bonnet
