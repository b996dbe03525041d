#!/usr/bin/env bash
# Fuzzes every file-facing entry point (tests/fuzz) with libFuzzer + ASan + UBSan for SECONDS
# each, JOBS harnesses at a time, and prints each one's executions, coverage and findings.
# usage: bench/fuzz.sh SECONDS [JOBS] [OUT_DIR]   (default 600 s, 2 jobs, /tmp/bonnet-fuzz)
# Needs clang and the Release build's binaries (build/bin) to write the HDF5 seeds. Findings
# (crash-*, leak-*, timeout-*, oom-*) land in OUT_DIR/<harness>/; each one, once fixed, goes
# into tests/fuzz/corpus/<harness>/, which the test suite replays.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-600}
JOBS=${2:-2}
OUT=${3:-/tmp/bonnet-fuzz}
BIN=build/bin
FUZZ_BUILD=${FUZZ_BUILD:-build-fuzz}
export GLOG_minloglevel=2 OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1

CC=clang CXX=clang++ cmake -S . -B "$FUZZ_BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DBONNET_FUZZ=ON -DBONNET_BUILD_TESTS=OFF >/dev/null
cmake --build "$FUZZ_BUILD" -j"$JOBS" >/dev/null
mkdir -p "$OUT"

# Seeds: the committed corpus, one file per format variant, small real meshes, and the files
# of a small pipeline run (representations, a stack, latent codes, a model config).
SEEDS=$OUT/seeds
rm -rf "$SEEDS" && mkdir -p "$SEEDS"
python3 tests/fuzz/make_seeds.py "$SEEDS"
for d in tests/fuzz/corpus/*/; do mkdir -p "$SEEDS/$(basename "$d")" && cp "$d"* "$SEEDS/$(basename "$d")/"; done
if [ -x "$BIN/bonnet-remesh" ]; then
  P=$OUT/pipeline && rm -rf "$P" && mkdir -p "$P"
  "$BIN/bonnet-generate-family" -o "$P/raw" --per-class 1 --level 2 --seed 3 2>/dev/null
  for m in "$P"/raw/*.off; do
    n=$(basename "$m" .off)
    cp "$m" "$SEEDS/mesh_off/$n.off"
    "$BIN/bonnet-remesh" "$m" -o "$P/$n.ply" --target-vertices 200 --quiet
    "$BIN/bonnet-conformal-map" "$P/$n.ply" -o "$P/$n.c.ply" --quiet
    "$BIN/bonnet-align" "$P/$n.c.ply" --surface "$P/$n.ply" -o "$P/$n.a.ply" --quiet
    "$BIN/bonnet-rasterize-to-icosphere" "$P/$n.ply" "$P/$n.a.ply" -o "$P/$n.h5" --level 0 \
      --patch 4 --quiet
    cp "$P/$n.ply" "$P/$n.a.ply" "$SEEDS/mesh_ply/"
  done
  "$BIN/bonnet-stack" "$P"/*.h5 -o "$P/stack.h5" --quiet
  mkdir -p "$SEEDS/hdf5" && cp "$P"/*.h5 "$SEEDS/hdf5/"
  if [ -x "$BIN/bonnet-train-vae" ]; then
    "$BIN/bonnet-train-vae" "$P/stack.h5" -o "$P/model" --epochs 1 --batch 2 --latent 8 \
      --threads 1 --quiet
    "$BIN/bonnet-sample" "$P/model" -o "$P/encoded" --mode encode --inputs "$P/stack.h5" --quiet
    cp "$P/model/latent.h5" "$SEEDS/hdf5/latent.h5"
    cp "$P/model/config.json" "$SEEDS/model_config/trained.json"
  fi
fi

# -fork=1 with -ignore_*: a finding is saved and the fuzzing goes on, so each harness gets its
# whole time. -close_fd_mask=3: the readers' messages would drown libFuzzer's (which it keeps).
HARNESSES=${HARNESSES:-$(cd "$FUZZ_BUILD/fuzz" && ls fuzz-* | sed "s/^fuzz-//")}
FUZZ_DIR=$(cd "$FUZZ_BUILD/fuzz" && pwd)
# libhdf5 (1.10.8, not ours) leaks on some corrupt files and asks malloc for exabytes on
# others, which without ASan returns NULL and becomes an HDF5 error: the hdf5 harness runs
# without leak detection and with NULL from such a malloc, so that it stops at what would hurt
# a release build (a crash, a hang, our own code's faults).
fuzz_one() {
  local h=$1 asan=${ASAN_OPTIONS:-} limit=-malloc_limit_mb=4096
  [ "$h" = hdf5 ] && asan=detect_leaks=0:allocator_may_return_null=1 && limit=
  mkdir -p "$OUT/$h" && cd "$OUT/$h" && rm -rf corpus && mkdir corpus
  ASAN_OPTIONS=$asan "$FUZZ_DIR/fuzz-$h" corpus "$SEEDS/$h" -max_total_time="$SECONDS_EACH" \
    -timeout=10 -rss_limit_mb=4096 $limit -close_fd_mask=3 -fork=1 -ignore_crashes=1 \
    -ignore_timeouts=1 -ignore_ooms=1 >log.txt 2>&1 || true
}
export -f fuzz_one
export OUT SEEDS SECONDS_EACH FUZZ_DIR
for h in $HARNESSES; do echo "$h"; done | xargs -P "$JOBS" -I{} bash -c 'fuzz_one {}'

printf '%-18s %12s %8s %8s %9s %9s  %s\n' harness executions "exec/s" edges corpus "o/t/c" findings
for h in $HARNESSES; do
  log=$OUT/$h/log.txt
  # Fork mode's status lines: "#EXECS: cov: EDGES ft: ... exec/s RATE ...".
  last=$(grep -a '^#[0-9]*: cov:' "$log" | tail -1 || true)
  execs=$(echo "$last" | sed -n 's/^#\([0-9]*\):.*/\1/p')
  cov=$(echo "$last" | sed -n 's/.* cov: \([0-9]*\).*/\1/p')
  rate=$(echo "$last" | sed -n "s/.* exec\/s \([0-9]*\).*/\1/p")
  faults=$(echo "$last" | sed -n "s/.*oom\/timeout\/crash: \([0-9/]*\).*/\1/p")
  units=$(ls "$OUT/$h/corpus" | wc -l || true)
  found=$(cd "$OUT/$h" && ls crash-* leak-* timeout-* oom-* slow-unit-* 2>/dev/null | wc -l || true)
  printf '%-18s %12s %8s %8s %9s %9s  %s\n' "$h" "$execs" "$rate" "$cov" "$units" "$faults" \
    "$found"
done
