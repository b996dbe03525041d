#!/usr/bin/env bash
# Remesh benchmark: armadillo (26k vertices) -> 10k vertices. Prints wall time, peak RSS and
# the quality figures from the manifest.
# usage: bench/bench_remesh.sh [BIN_DIR] [MESH_DIR]
set -euo pipefail
bin=${1:-build/bin}
meshes=${2:-build/data/meshes}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for spec in armadillo:10000 armadillo:5000 bunny00:10000; do
  name=${spec%%:*} n=${spec##*:}
  "$bin/bonnet-remesh" "$meshes/$name.off" -o "$out/$name.ply" --target-vertices "$n" --quiet
  python3 - "$out/$name.ply.manifest.json" "$name" "$n" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); q = m["quality"]
print(f"remesh {sys.argv[2]} ({q['input']['vertices']} v) -> {sys.argv[3]}: "
      f"{m['wall_time_s']:.2f} s, peak RSS {m['peak_rss_mib']:.0f} MiB, V={q['vertices']}, "
      f">=20deg {100*q['fraction_min_angle_ge_20']:.2f}%, std log(A/Abar) {q['area_log_std']:.3f}, "
      f"Hausdorff {100*q['hausdorff_relative']:.2f}% of diagonal")
PY
done
