#!/usr/bin/env bash
# Rasterization benchmark: a 10k-vertex shape at L=2, P=32 (target under 1 s), and the disk
# variant at 256 x 256. Prints wall time and peak memory from the manifests.
# usage: bench/bench_raster.sh [BIN_DIR] [MESH_DIR]
set -euo pipefail
bin=${1:-build/bin}
meshes=${2:-build/data/meshes}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for name in armadillo mushroom; do
  "$bin/bonnet-remesh" "$meshes/$name.off" -o "$out/$name.ply" --target-vertices 10000 --quiet
  "$bin/bonnet-conformal-map" "$out/$name.ply" -o "$out/$name.c.ply" --quiet
  "$bin/bonnet-align" "$out/$name.c.ply" --surface "$out/$name.ply" -o "$out/$name.a.ply" --quiet
  "$bin/bonnet-rasterize-to-icosphere" "$out/$name.ply" "$out/$name.a.ply" -o "$out/$name.h5" --quiet
  python3 - "$out/$name.h5.manifest.json" "$name" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); q = m["quality"]
print(f"rasterize {sys.argv[2]} (10k vertices) -> {'x'.join(map(str, q['shape']))}: "
      f"{m['wall_time_s']:.2f} s, peak RSS {m['peak_rss_mib']:.0f} MiB")
PY
done
