#include "linalg/blas_threads.h"

#include <dlfcn.h>

namespace bonnet {

void set_blas_threads(int threads) {
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
    set(threads);
}

namespace {
using GetLevels = int (*)();
using SetLevels = void (*)(int);
GetLevels get_levels() {
  static const auto f =
      reinterpret_cast<GetLevels>(dlsym(RTLD_DEFAULT, "omp_get_max_active_levels"));
  return f;
}
SetLevels set_levels() {
  static const auto f =
      reinterpret_cast<SetLevels>(dlsym(RTLD_DEFAULT, "omp_set_max_active_levels"));
  return f;
}
}  // namespace

// No active level allowed: every region, whatever its num_threads clause, gets one thread.
SerialOpenMP::SerialOpenMP() {
  if (get_levels() && set_levels()) {
    saved_levels_ = get_levels()();
    set_levels()(0);
  }
}

SerialOpenMP::~SerialOpenMP() {
  if (saved_levels_ >= 0) set_levels()(saved_levels_);
}

}  // namespace bonnet
