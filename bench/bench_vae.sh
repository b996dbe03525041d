#!/usr/bin/env bash
# Training speed and memory of bonnet-train-vae: seconds per epoch and peak RSS for
#   sphere, 200 shapes at P = 16 and P = 32 (the generated family, replicated to 200).
# The disk figure (the teeth) comes from bench/bench_generative.py.
# usage: bench_vae.sh BIN_DIR [EPOCHS]
set -euo pipefail
BIN=$(realpath "$1")
EPOCHS=${2:-2}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
W=${BONNET_BENCH_WORK:-/tmp/bonnet-bench-vae}
mkdir -p "$W"
export GLOG_minloglevel=2
cd "$ROOT"
# BONNET_FAMILY_WORK: an existing work directory of DATASET=generated (remesh/ and align/).
FAMILY=${BONNET_FAMILY_WORK:-$W/family}
[ -n "${BONNET_FAMILY_WORK:-}" ] ||
  make -s -f Makefile.pipeline -j"$(nproc)" WORK="$W/family" DATASET=generated align QUIET=--quiet >/dev/null
epoch() {  # stack, label
  "$BIN/bonnet-train-vae" "$1" -o "$W/model-$2" --epochs "$EPOCHS" --batch 8 --quiet
  python3 - "$W/model-$2/model.pt.manifest.json" "$2" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
h = m["quality"]["history"]
s = sorted(e["seconds"] for e in h)
print("%-28s %4d shapes  %7.1f s/epoch (median of %d)  peak %6.0f MiB" % (
    sys.argv[2], m["quality"]["train_count"] + m["quality"]["val_count"], s[len(s) // 2], len(s),
    m["peak_rss_mib"]))
PY
}
for P in 16 32; do
  files=()
  for n in "$FAMILY"/remesh/*.ply; do
    s=$(basename "$n" .ply)
    h5="$W/p$P/$s.h5"
    mkdir -p "$W/p$P"
    [ -s "$h5" ] || "$BIN/bonnet-rasterize-to-icosphere" "$n" "$FAMILY/align/$s.ply" -o "$h5" --patch "$P" --quiet
    files+=("$h5")
  done
  all=()
  while [ ${#all[@]} -lt 200 ]; do all+=("${files[@]}"); done
  "$BIN/bonnet-stack" "${all[@]:0:200}" -o "$W/sphere-p$P.h5" --quiet
  epoch "$W/sphere-p$P.h5" "sphere L=2 P=$P"
done
echo "disk (teeth): bench/bench_generative.py prints the seconds per epoch of the teeth model"
