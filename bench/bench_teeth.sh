#!/usr/bin/env bash
# Teeth fidelity benchmark: every tooth of the teeth data (pnas, hdm) at 5k vertices, directly
# from its disk map and through its 256² tensor (tests/stages/teeth_one.sh), JOBS at a time,
# then the table with medians, worst cases and the targets (tests/stages/teeth_table.py).
# usage: bench/bench_teeth.sh [BIN_DIR] [TEETH_DIR] [JOBS] [OUT_DIR]
set -uo pipefail
bin=${1:-build/bin}
teeth=${2:-../shared/data/teeth}
jobs=${3:-2}
out=${4:-$(mktemp -d)}
here=$(dirname "$0")/../tests/stages
[ -d "$teeth/pnas" ] || { echo "bench_teeth: no teeth data in $teeth (see docs/results.md#teeth)"; exit 1; }
mkdir -p "$out"
ls "$teeth"/pnas/*.off "$teeth"/hdm/*.off |
  OPENBLAS_NUM_THREADS=1 xargs -P "$jobs" -n 1 "$here/teeth_one.sh" "$bin" "$out"
python3 "$here/teeth_table.py" "$out"
