#!/usr/bin/env bash
# conformal-map + align benchmark: armadillo remeshed to 10k and bunny00 to 50k vertices
# (targets: under 1 s and 10 s on 2 cores). Prints the stage wall times and quality.
# usage: bench/bench_param.sh [BIN_DIR] [MESH_DIR]
set -euo pipefail
bin=${1:-build/bin}
meshes=${2:-build/data/meshes}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for spec in armadillo:10000 bunny00:10000 bunny00:50000; do
  name=${spec%%:*} n=${spec##*:}
  "$bin/bonnet-remesh" "$meshes/$name.off" -o "$out/$name$n.ply" --target-vertices "$n" --quiet
  for method in flash cmcf; do
    "$bin/bonnet-conformal-map" "$out/$name$n.ply" -o "$out/$name$n.$method.ply" --method "$method" --quiet
    "$bin/bonnet-align" "$out/$name$n.$method.ply" --surface "$out/$name$n.ply" -o "$out/$name$n.$method.al.ply" --quiet
    python3 - "$out/$name$n.$method.ply.manifest.json" "$out/$name$n.$method.al.ply.manifest.json" "$name" "$n" "$method" <<'PY'
import json, sys
c = json.load(open(sys.argv[1])); a = json.load(open(sys.argv[2])); q = c["quality"]
print(f"{sys.argv[3]} {sys.argv[4]} v, {sys.argv[5]}: conformal-map {c['wall_time_s']:.2f} s "
      f"({c['peak_rss_mib']:.0f} MiB), align {a['wall_time_s']:.2f} s; mean angle error "
      f"{q['mean_angle_error_deg']:.2f} deg, p99 {q['p99_angle_error_deg']:.1f}, flips {q['flipped_triangles']}, "
      f"untangled {q['solver']['untangled_vertices']}, |mu| {a['quality']['centering']['final_mu']:.1e}")
PY
  done
done
