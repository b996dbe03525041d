// bonnet-bench-gemm [SECONDS]: the single-precision GEMM rate of LibTorch's BLAS at 1 … nproc
// threads on 512² to 2048² matrices, and of a wide convolution through LibTorch's conv path:
// the peaks that bench/bench_vae.sh judges training against.
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "learn/vae.h"

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 2.0;
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  for (int threads = 1; threads <= cores; ++threads) {
    const char* plural = threads == 1 ? " " : "s";
    for (int64_t n : {512, 1024, 2048})
      std::printf("sgemm %4lld x %-4lld          %d thread%s %8.1f GFLOP/s\n",
                  static_cast<long long>(n), static_cast<long long>(n), threads, plural,
                  bonnet::gemm_gflops(n, threads, seconds));
    std::printf("conv 3x3 128 -> 128, 64 x 32² %d thread%s %8.1f GFLOP/s\n", threads, plural,
                bonnet::conv_gflops(threads, seconds));
  }
}
