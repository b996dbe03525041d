#include "linalg/blas_threads.h"

#include <dlfcn.h>

namespace bonnet {

void set_blas_threads(int threads) {
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
    set(threads);
}

namespace {
// OpenMP's max-active-levels setter and getter, where an OpenMP runtime is loaded.
struct ActiveLevels {
  int (*get)() = nullptr;
  void (*set)(int) = nullptr;
};
const ActiveLevels& active_levels() {
  static const ActiveLevels f{
      reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "omp_get_max_active_levels")),
      reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "omp_set_max_active_levels"))};
  return f;
}
}  // namespace

// No active level allowed: every region, whatever its num_threads clause, gets one thread.
SerialOpenMP::SerialOpenMP() {
  const ActiveLevels& levels = active_levels();
  if (levels.get && levels.set) {
    saved_levels_ = levels.get();
    levels.set(0);
  }
}

SerialOpenMP::~SerialOpenMP() {
  if (saved_levels_ >= 0) active_levels().set(saved_levels_);
}

}  // namespace bonnet
