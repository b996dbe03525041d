#pragma once
// The threads of the numerical libraries behind the geometry: the system BLAS (OpenBLAS behind
// CHOLMOD, ARPACK and LibTorch's matrix products) and CHOLMOD's OpenMP regions
// (docs/design.md#threads).

namespace bonnet {

/// Sets OpenBLAS's thread count. Looked up at run time: the BLAS behind libblas.so.3 is chosen
/// by the system's alternatives and may not be OpenBLAS, in which case nothing changes.
void set_blas_threads(int threads);

/// While alive, OpenMP parallel regions run on the calling thread alone. CHOLMOD's supernodal
/// factorization opens regions with a fixed thread count compiled into the library (four in
/// Debian's), which neither OMP_NUM_THREADS nor omp_set_num_threads caps; on few cores their
/// wake-ups and waits cost more than the copies into the supernodes they share out, and the
/// result is the same on one thread (docs/design.md#threads). Looked up at run time like the
/// BLAS: nothing changes where no OpenMP runtime is loaded.
class SerialOpenMP {
 public:
  SerialOpenMP();
  ~SerialOpenMP();
  SerialOpenMP(const SerialOpenMP&) = delete;
  SerialOpenMP& operator=(const SerialOpenMP&) = delete;

 private:
  int saved_levels_ = -1;  // -1: nothing to restore
};

}  // namespace bonnet
