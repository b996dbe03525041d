#!/usr/bin/env bash
# The test command: installs dependencies, builds, runs every test but the "slow" label, then
# builds with AddressSanitizer + UBSan and runs the fast tests under it.
set -euo pipefail
cd "$(dirname "$0")/.."
# Each phase's end is logged with the seconds since the start, so a slow CI run says where.
phase() { echo "run-tests: $1 done at ${SECONDS} s"; }
scripts/install-deps.sh
phase "packages"
scripts/build.sh
phase "Release build"
# The test programs are independent processes (own temp dirs), so ctest runs them side by side,
# one per core, each with one BLAS / OpenMP thread: with all-core threads in every process the
# cores are oversubscribed and the threads spend their time yielding (a folded round trip at
# 10k, alone: 175 CPU s with 2 threads, 59 of them system time; 140 s with one). The Slurm
# test mostly waits on the scheduler, so it gets a slot beyond the cores.
# (nproc without the OpenMP variables, which it would return instead of the core count.)
cores=$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1} OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
ctest --test-dir build --output-on-failure -j"$((cores + 1))" -LE slow
phase "Release tests"
if [ "${BONNET_SKIP_SANITIZE:-0}" != 1 ]; then
  # -O1 without -g: sanitizers keep their checks, the build is much quicker than RelWithDebInfo.
  # Without the LibTorch stages (not built with the sanitizers).
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS=-O1 -DBONNET_SANITIZE=ON -DBONNET_WITH_LEARN=OFF >/dev/null
  cmake --build build-asan -j"$cores"
  phase "sanitizer build"
  # Label "reruns" (the DAG, faults and determinism scripts) runs every stage again and again on
  # the code paths the stage tests already take under the sanitizers: the Release pass runs them.
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j"$cores" -L fast -LE reruns
  phase "sanitizer tests"
fi
