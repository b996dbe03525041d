#!/usr/bin/env bash
# Training speed and memory of bonnet-train-vae: seconds per epoch, peak RSS and the FLOP rate
# against LibTorch's sgemm peak (bonnet-bench-gemm) for
#   sphere, 200 shapes at P = 16 and P = 32 (the generated family, replicated to 200).
#   disk, 128 shapes on the 256² grid.
# usage: bench_vae.sh BIN_DIR [EPOCHS] [MESH_DIR]
set -euo pipefail
BIN=$(realpath "$1")
EPOCHS=${2:-3}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
MESHES=${3:-$ROOT/build/data/meshes}
W=${BONNET_BENCH_WORK:-/tmp/bonnet-bench-vae}
mkdir -p "$W"
export GLOG_minloglevel=2
cd "$ROOT"
# BONNET_FAMILY_WORK: an existing work directory of DATASET=generated (remesh/ and align/).
FAMILY=${BONNET_FAMILY_WORK:-$W/family}
[ -n "${BONNET_FAMILY_WORK:-}" ] ||
  make -s -f Makefile.pipeline -j"$(nproc)" WORK="$W/family" DATASET=generated align QUIET=--quiet >/dev/null
# The machine's peak: LibTorch's sgemm at 2048² with every core (the threads training uses).
"$BIN/bonnet-bench-gemm" 2 | tee "$W/gemm.txt"
PEAK=$(awk '/2048 x 2048/ {g = $(NF - 1)} END {print g}' "$W/gemm.txt")
epoch() {  # stack, label, extra training flags...
  local stack=$1 label=$2
  shift 2
  "$BIN/bonnet-train-vae" "$stack" -o "$W/model" --epochs "$EPOCHS" --batch 8 --quiet "$@"
  "$BIN/bonnet-train-vae" "$stack" --describe "$@" >"$W/describe.txt"
  python3 - "$W/model/model.pt.manifest.json" "$label" "$W/describe.txt" "$PEAK" <<'PY'
import json, re, sys
m = json.load(open(sys.argv[1]))
q = m["quality"]
s = sorted(e["seconds"] for e in q["history"])
sec = s[len(s) // 2]
fwd, step = map(float, re.search(r"MFLOP per item: forward ([\d.]+), training step ([\d.]+)",
                                 open(sys.argv[3]).read()).groups())
# An epoch: a training step per training item, a forward pass per validation item.
gflop = (q["train_count"] * step + q["val_count"] * fwd) * 1e-3
rate = gflop / sec
print("%-28s %4d shapes  %7.1f s/epoch (median of %d)  peak %6.0f MiB  %6.1f GFLOP/epoch"
      "  %5.1f GFLOP/s = %4.1f %% of sgemm" % (
          sys.argv[2], q["train_count"] + q["val_count"], sec, len(s), m["peak_rss_mib"], gflop,
          rate, 100 * rate / float(sys.argv[4])))
PY
}
stack_of() {  # count, output, files...: the files repeated to count shapes, stacked
  local n=$1 out=$2
  shift 2
  local all=()
  while [ ${#all[@]} -lt "$n" ]; do all+=("$@"); done
  "$BIN/bonnet-stack" "${all[@]:0:$n}" -o "$out" --quiet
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
  stack_of 200 "$W/sphere-p$P.h5" "${files[@]}"
  epoch "$W/sphere-p$P.h5" "sphere L=2 P=$P"
done
# disk, 128 shapes on the default 256² grid: two CGAL disks (mushroom, nefertiti) at 5k, the
# same count and size as the teeth's training set.
files=()
for s in mushroom nefertiti; do
  h5="$W/disk/$s.h5"
  mkdir -p "$W/disk"
  [ -s "$h5" ] || { "$BIN/bonnet-remesh" "$MESHES/$s.off" -o "$W/disk/$s.ply" --target-vertices 5000 --quiet &&
    "$BIN/bonnet-conformal-map" "$W/disk/$s.ply" -o "$W/disk/$s.c.ply" --quiet &&
    "$BIN/bonnet-align" "$W/disk/$s.c.ply" --surface "$W/disk/$s.ply" -o "$W/disk/$s.a.ply" --quiet &&
    "$BIN/bonnet-rasterize-to-icosphere" "$W/disk/$s.ply" "$W/disk/$s.a.ply" -o "$h5" --quiet; }
  files+=("$h5")
done
stack_of 128 "$W/disk-256.h5" "${files[@]}"
epoch "$W/disk-256.h5" "disk 256x256"
