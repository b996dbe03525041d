#!/usr/bin/env bash
# Reconstruction benchmark (target: dirac-reconstruct + area-calibrate under 15 s on 2 cores
# for 10k vertices): armadillo remeshed to 10k, its aligned sphere with the original h, both
# operators, then cvt from its tensor. Prints wall time, peak memory and the time split of the
# flow (assembly / factorization / solves / Poisson).
# usage: bench/bench_recon.sh [BIN_DIR] [MESH_DIR]
set -euo pipefail
bin=${1:-build/bin}
meshes=${2:-build/data/meshes}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
n=10000
"$bin/bonnet-remesh" "$meshes/armadillo.off" -o "$out/s.ply" --target-vertices $n --quiet
"$bin/bonnet-conformal-map" "$out/s.ply" -o "$out/c.ply" --quiet
"$bin/bonnet-align" "$out/c.ply" --surface "$out/s.ply" -o "$out/a.ply" --quiet
"$bin/bonnet-rasterize-to-icosphere" "$out/s.ply" "$out/a.ply" -o "$out/r.h5" --quiet
"$bin/bonnet-cvt" "$out/r.h5" -o "$out/cvt.ply" --quiet
for op in face vertex; do
  "$bin/bonnet-dirac-reconstruct" "$out/a.ply" --target-surface "$out/s.ply" --operator $op -o "$out/$op.ply" --quiet
  "$bin/bonnet-area-calibrate" "$out/$op.ply" -o "$out/$op.cal.ply" --quiet
done
python3 - "$out" $n <<'PY'
import json, sys
d, n = sys.argv[1], sys.argv[2]
m = lambda p: json.load(open(f"{d}/{p}.manifest.json"))
cvt = m("cvt.ply")
print(f"cvt ({cvt['quality']['vertices']} points, {cvt['quality']['iterations']} Lloyd iterations): "
      f"{cvt['wall_time_s']:.2f} s, {cvt['peak_rss_mib']:.0f} MiB")
for op in ("face", "vertex"):
    r, c = m(f"{op}.ply"), m(f"{op}.cal.ply")
    steps = r["quality"]["steps"]
    split = {k: sum(s[k + "_seconds"] for s in steps) for k in ("assembly", "factorization", "solve", "poisson")}
    print(f"armadillo {n} v, {op}: dirac-reconstruct {r['wall_time_s']:.2f} s ({len(steps)} steps, "
          f"{r['peak_rss_mib']:.0f} MiB; assembly {split['assembly']:.2f}, factorization "
          f"{split['factorization']:.2f}, solves {split['solve']:.2f}, Poisson {split['poisson']:.2f} s) "
          f"+ area-calibrate {c['wall_time_s']:.2f} s ({c['peak_rss_mib']:.0f} MiB) = "
          f"{r['wall_time_s'] + c['wall_time_s']:.2f} s; r.W/W {r['quality']['relative_willmore']:.3f}")
PY
