#!/usr/bin/env bash
# Fidelity on the paper's own disk data: N teeth (spread over the pnas and hdm collections) at
# 5k vertices, directly from the disk map with the original h and through the 256² tensor
# (reconstruct_one.sh). Asserts the direct targets (median CD-L1 <= 0.5 %, worst <= 1 %, median
# r.W/W <= 0.01) and the round trip's (median <= 0.5 %, worst <= 1 %); the figures are in
# docs/results.md. Skips (exit 77) without the data.
# usage: test_teeth.sh BIN_DIR TEETH_DIR [N]
set -u
BIN=$1 TEETH=$2 N=${3:-10}
here=$(dirname "$0")
[ -d "$TEETH/pnas" ] && [ -d "$TEETH/hdm" ] || { echo "SKIP: no teeth data in $TEETH"; exit 77; }
. "$here/lib.sh"
all=$(ls "$TEETH"/pnas/*.off "$TEETH"/hdm/*.off)
total=$(echo "$all" | wc -l)
# Every k-th tooth, so that both collections are in.
echo "$all" | awk -v k=$(( total / N )) -v n="$N" 'NR % k == 1 && c++ < n' |
  OPENBLAS_NUM_THREADS=1 xargs -P 2 -n 1 "$here/reconstruct_one.sh" "$BIN" "$T" || bad "a tooth failed"
python3 "$here/teeth_table.py" "$T" --assert-direct --trip-bounds 0.005 0.01 && ok || bad "targets missed"
report
