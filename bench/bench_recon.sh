#!/usr/bin/env bash
# Reconstruction benchmark (issue target: dirac-reconstruct to convergence + area-calibrate
# within 5 s on 2 cores at 10k vertices; the vertex baseline within 1 s per step). Three 10k
# surfaces: armadillo and bunny00 remeshed, and a folded member of the generated sulcal class
# (limb-free, the flow's convergence case). Each is rebuilt from its aligned sphere with the
# original h by both operators, then calibrated; armadillo also through cvt from its tensor.
# Prints one row per run: steps, wall time, peak memory and the split (assembly /
# factorization / solves / Poisson / the rest: I/O, setup, r.W and normalization), per step
# and in all, the calibration, and CD-L1 of the calibrated result against the remesh. With the
# teeth data (TEETH_DIR), five teeth at 5k (pnas B03, D09, H10; hdm M818, M820) directly and
# through their tensors (tests/stages/reconstruct_one.sh): steps, seconds (flow + calibration)
# and CD-L1 of each, one at a time.
# usage: bench/bench_recon.sh [BIN_DIR] [MESH_DIR] [TEETH_DIR]
set -euo pipefail
bin=${1:-build/bin}
meshes=${2:-build/data/meshes}
teeth=${3:-../shared/data/teeth}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
n=10000
"$bin/bonnet-generate-family" -o "$out/raw" --classes sulcal --per-class 1 --level 6 \
  --sulcal-amplitude 0.09 2>/dev/null
for s in armadillo bunny00 sulcal; do
  src=$meshes/$s.off
  [ $s = sulcal ] && src=$out/raw/sulcal_000.off
  "$bin/bonnet-remesh" "$src" -o "$out/$s.s.ply" --target-vertices $n --quiet
  "$bin/bonnet-conformal-map" "$out/$s.s.ply" -o "$out/$s.c.ply" --quiet
  "$bin/bonnet-align" "$out/$s.c.ply" --surface "$out/$s.s.ply" -o "$out/$s.a.ply" --quiet
  for op in face vertex; do
    "$bin/bonnet-dirac-reconstruct" "$out/$s.a.ply" --target-surface "$out/$s.s.ply" \
      --operator $op -o "$out/$s.$op.ply" --quiet
    "$bin/bonnet-area-calibrate" "$out/$s.$op.ply" -o "$out/$s.$op.cal.ply" --quiet
    "$bin/bonnet-evaluate" "$out/$s.s.ply" "$out/$s.$op.cal.ply" -o "$out/$s.$op.e.json" --quiet
  done
done
"$bin/bonnet-rasterize-to-icosphere" "$out/armadillo.s.ply" "$out/armadillo.a.ply" -o "$out/r.h5" --quiet
"$bin/bonnet-cvt" "$out/r.h5" -o "$out/cvt.ply" --quiet
python3 - "$out" $n <<'PY'
import json, sys
d, n = sys.argv[1], sys.argv[2]
m = lambda p: json.load(open(f"{d}/{p}.manifest.json"))
cvt = m("cvt.ply")
print(f"cvt ({cvt['quality']['vertices']} points, {cvt['quality']['iterations']} Lloyd iterations): "
      f"{cvt['wall_time_s']:.2f} s, {cvt['peak_rss_mib']:.0f} MiB")
print(f"{'surface':10} {'op':6} {'steps':>5} {'r.W/W':>8} {'flow s':>7} {'MiB':>5} | per step: "
      f"{'asm':>5} {'fact':>5} {'solve':>5} {'Pois':>5} {'total':>5} {'iters':>5} | {'rest s':>6} | "
      f"{'calib s':>7} {'MiB':>5} | {'sum s':>6} {'CD-L1 %':>7}")
for s in ("armadillo", "bunny00", "sulcal"):
    for op in ("face", "vertex"):
        r, c = m(f"{s}.{op}.ply"), m(f"{s}.{op}.cal.ply")
        steps = r["quality"]["steps"]
        k = len(steps)
        split = {x: sum(st[x + "_seconds"] for st in steps) / k
                 for x in ("assembly", "factorization", "solve", "poisson")}
        per = sum(st["seconds"] for st in steps) / k
        iters = sum(st["inverse_iterations"] for st in steps) / k
        rest = r["wall_time_s"] - per * k
        print(f"{s:10} {op:6} {k:5d} {r['quality']['relative_willmore']:8.4f} "
              f"{r['wall_time_s']:7.2f} {r['peak_rss_mib']:5.0f} | per step: "
              f"{split['assembly']:5.3f} {split['factorization']:5.3f} {split['solve']:5.3f} "
              f"{split['poisson']:5.3f} {per:5.3f} {iters:5.1f} | {rest:6.2f} | "
              f"{c['wall_time_s']:7.2f} {c['peak_rss_mib']:5.0f} | "
              f"{r['wall_time_s'] + c['wall_time_s']:6.2f} "
              f"{100 * json.load(open(f'{d}/{s}.{op}.e.json'))['chamfer_l1']:7.3f}")
PY
if [ -d "$teeth/pnas" ]; then
  mkdir -p "$out/teeth"
  for f in "$teeth"/pnas/{B03,D09,H10}.off "$teeth"/hdm/*_{M818,M820}.off; do
    bash "$(dirname "$0")/../tests/stages/reconstruct_one.sh" "$bin" "$out/teeth" "$f"
  done
  python3 - "$out/teeth" <<'PY'
import glob, json, sys
print(f"{'tooth (5k)':24} {'direct: steps':>13} {'s':>6} {'CD-L1 %':>8} | {'trip: steps':>11} {'s':>6} {'CD-L1 %':>8}")
for p in sorted(glob.glob(sys.argv[1] + "/*.json")):
    r = json.load(open(p))
    if "trip_steps" not in r:
        continue
    print(f"{r['shape']:24} {r['steps']:13d} {r['seconds']:6.1f} {100 * r['chamfer_l1']:8.3f} | "
          f"{r['trip_steps']:11d} {r['trip_seconds']:6.1f} {100 * r['trip_chamfer_l1']:8.3f}")
PY
else
  echo "bench_recon: no teeth data in $teeth: the tooth rows are skipped"
fi
# The peer: Keenan Crane's SpinXForm (2011, BSD-2), per step on the same three aligned 10k maps,
# where SPINXFORM_SRC names a checkout of its sources (Mesh.h, Mesh.cpp, ...; not bundled).
# rho per face is the curvature change of the Bonnet flow's first step there (step length
# 0.25 of the gap between the target's mean curvature and the sphere's).
if [ -n "${SPINXFORM_SRC:-}" ] && [ -f "$SPINXFORM_SRC/Mesh.h" ]; then
  srcs=()
  for f in Mesh Quaternion QuaternionMatrix Vector LinearSolver EigenSolver Image; do
    srcs+=("$SPINXFORM_SRC/$f.cpp")
  done
  g++ -O3 -march=native -w -I"$SPINXFORM_SRC" "$(dirname "$0")/spinxform/step.cpp" "${srcs[@]}" \
    -o "$out/spinxform-step"
  for s in armadillo bunny00 sulcal; do
    python3 - "$(dirname "$0")/../tests/stages" "$out/$s.a.ply" "$out/$s.obj" "$out/$s.rho" <<'PY'
import math, sys
sys.path.insert(0, sys.argv[1])
from plyutil import cross, read_ply_fields, sub  # noqa: E402
src, obj, rho = sys.argv[2:]
p, faces, fields = read_ply_fields(src)
areas = [0.5 * math.sqrt(sum(x * x for x in cross(sub(p[b], p[a]), sub(p[c], p[a]))))
         for a, b, c in faces]
radius = math.sqrt(sum(areas) / (4 * math.pi))
with open(obj, "w") as o:
    o.writelines(f"v {x} {y} {z}\n" for x, y, z in p)
    o.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces)
with open(rho, "w") as o:
    o.writelines(f"{0.25 * (hf / math.sqrt(af) - 1 / radius)}\n"
                 for hf, af in zip(fields["h"], areas))
PY
    printf '%-10s ' "$s"
    "$out/spinxform-step" "$out/$s.obj" "$out/$s.rho" 3 2>&1 >"$out/$s.spinxform.log" | tail -1
  done
else
  echo "bench_recon: SPINXFORM_SRC unset (a SpinXForm checkout): the peer's rows are skipped"
fi
