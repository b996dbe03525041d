#!/usr/bin/env bash
# Teeth fidelity benchmark: every tooth of the teeth data (pnas, hdm) at 5k vertices, directly
# from its disk map and through its 256² tensor (tests/stages/reconstruct_one.sh), JOBS at a time,
# then the table with medians, worst cases and the targets (tests/stages/teeth_table.py).
# TEETH_DIRECT_ONLY=1 skips the round trips; teeth already in OUT_DIR are not rerun.
# usage: bench/bench_teeth.sh [BIN_DIR] [TEETH_DIR] [JOBS] [OUT_DIR]
set -uo pipefail
bin=${1:-build/bin}
teeth=${2:-../shared/data/teeth}
jobs=${3:-2}
out=${4:-$(mktemp -d)}
here=$(dirname "$0")/../tests/stages
[ -d "$teeth/pnas" ] || { echo "bench_teeth: no teeth data in $teeth (see docs/results.md#teeth-and-other-disks)"; exit 1; }
mkdir -p "$out"
for f in "$teeth"/pnas/*.off "$teeth"/hdm/*.off; do
  [ -f "$out/$(basename "$f" .off).json" ] || echo "$f"
done |
  DIRECT_ONLY=${TEETH_DIRECT_ONLY:-0} OPENBLAS_NUM_THREADS=1 xargs -P "$jobs" -n 1 \
    "$here/reconstruct_one.sh" "$bin" "$out"
python3 "$here/teeth_table.py" "$out"
