#pragma once
// The system BLAS's thread count (OpenBLAS behind CHOLMOD, ARPACK and LibTorch's matrix
// products; docs/design.md#threads).

namespace bonnet {

/// Sets OpenBLAS's thread count. Looked up at run time: the BLAS behind libblas.so.3 is chosen
/// by the system's alternatives and may not be OpenBLAS, in which case nothing changes.
void set_blas_threads(int threads);

}  // namespace bonnet
