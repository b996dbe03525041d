#!/usr/bin/env bash
# conformal-map on every CGAL mesh (issue target: every closed genus-0 and disk mesh maps with
# 0 flips and no failure at 1k, 3k, 5k and 10k vertices). Each mesh of MESH_DIR is remeshed
# to each size and mapped with the default method; meshes conformal-map refuses for their
# topology (exit 3: genus > 0, several boundary loops) are listed once as skipped. Prints one
# row per mesh and size (mean angle error, flips, untangled vertices, time, status) and a
# summary. JOBS meshes at a time (default 2).
# usage: bench/bench_conformal_all.sh [BIN_DIR] [MESH_DIR] [SIZES]
set -uo pipefail
bin=${1:-build/bin}
meshes=${2:-build/data/meshes}
sizes=${3:-1000 3000 5000 10000}
jobs=${JOBS:-2}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
one() {  # mesh file -> rows in $out/NAME.tsv
  local f=$1 s n d rc
  s=$(basename "${f%.*}")
  d=$out/$s
  for n in $sizes; do
    if ! "$bin/bonnet-remesh" "$f" -o "$d.$n.ply" --target-vertices "$n" --quiet 2>"$d.$n.err"; then
      printf "%s\t%s\tremesh-failed\t%s\n" "$s" "$n" "$(head -c 150 "$d.$n.err" | tr '\t\n' '  ')" >>"$d.tsv"
      return
    fi
    "$bin/bonnet-conformal-map" "$d.$n.ply" -o "$d.$n.c.ply" --quiet 2>"$d.$n.err"
    rc=$?
    if [ $rc -eq 3 ] && grep -q "no canonical domain" "$d.$n.err"; then
      printf "%s\t%s\tskipped\t%s\n" "$s" "$n" "$(sed 's/.*: no canonical/no canonical/' "$d.$n.err" | head -c 60)" >>"$d.tsv"
      return
    fi
    if [ $rc -ne 0 ]; then
      printf "%s\t%s\tFAILED\t%s\n" "$s" "$n" "$(head -c 150 "$d.$n.err" | tr '\t\n' '  ')" >>"$d.tsv"
      continue
    fi
    python3 - "$d.$n.c.ply.manifest.json" "$s" "$n" >>"$d.tsv" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); q = m["quality"]
status = "ok" if q["flipped_triangles"] == 0 else "FLIPS"
print(f"{sys.argv[2]}\t{sys.argv[3]}\t{status}\t{q['domain']} {q['method']}: mean angle error "
      f"{q['mean_angle_error_deg']:.2f} deg, flips {q['flipped_triangles']}, untangled "
      f"{q['solver']['untangled_vertices']}, {m['wall_time_s']:.2f} s")
PY
  done
}
export -f one
export bin out sizes
ls "$meshes"/*.off "$meshes"/*.ply 2>/dev/null | xargs -P "$jobs" -I{} bash -c 'one "$@"' _ {}
cat "$out"/*.tsv | sort -t$'\t' -k1,1 -k2,2n | tee "$out/all.tsv" | column -t -s$'\t'
echo
awk -F'\t' '$3 == "ok" {ok++} $3 == "FLIPS" {fl++} $3 == "FAILED" {fa++} $3 == "skipped" {sk++}
  $3 == "remesh-failed" {rf++}
  END {printf "mapped without flips %d, with flips %d, failed %d; meshes skipped for topology %d, not remeshable %d\n", ok, fl, fa, sk, rf}' "$out/all.tsv"
