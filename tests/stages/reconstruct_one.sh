#!/usr/bin/env bash
# One mesh through the reconstruction (the teeth and folded-surface tests and benchmarks):
# remeshed to VERTICES (default 5000), conformal map, aligned; directly from the aligned
# parameterization with its own h (dirac-reconstruct --target-surface, area-calibrate), and,
# unless DIRECT_ONLY=1, the full round trip through its tensor (rasterize, cvt,
# dirac-reconstruct, area-calibrate). Writes OUT/NAME.json with the figures (W, r.W/W, steps,
# CD-L1 and Hausdorff against the remesh, relative to its bounding-box diagonal, seconds of
# reconstruction + calibration). REMESH_ARGS adds flags to remesh; RASTER_ARGS and CVT_ARGS
# add flags to the round trip's rasterize and cvt, e.g. RASTER_ARGS="--patch 64" CVT_ARGS="--lloyd-exponent 2
# --iterations 40" (docs/results.md#lloyds-weight-and-the-round-trips-seed-noise).
# usage: reconstruct_one.sh BIN_DIR OUT_DIR MESH.off [VERTICES]
set -u
BIN=$1 OUT=$2 f=$3 V=${4:-5000}
s=$(basename "$f" .off) d=$OUT/$s
run() { "$@" --quiet 2>>"$d.log" || { echo "$s: $(basename "$1") failed (log $d.log)" >&2; exit 1; }; }
run "$BIN/bonnet-remesh" "$f" -o "$d.r.ply" --target-vertices "$V" ${REMESH_ARGS:-}
run "$BIN/bonnet-conformal-map" "$d.r.ply" -o "$d.c.ply"
run "$BIN/bonnet-align" "$d.c.ply" --surface "$d.r.ply" -o "$d.a.ply"
run "$BIN/bonnet-dirac-reconstruct" "$d.a.ply" --target-surface "$d.r.ply" -o "$d.d.ply"
run "$BIN/bonnet-area-calibrate" "$d.d.ply" -o "$d.f.ply"
run "$BIN/bonnet-evaluate" "$d.r.ply" "$d.f.ply" -o "$d.e.json"
if [ "${DIRECT_ONLY:-0}" != 1 ]; then
  run "$BIN/bonnet-rasterize-to-icosphere" "$d.r.ply" "$d.a.ply" -o "$d.h5" ${RASTER_ARGS:-}
  run "$BIN/bonnet-cvt" "$d.h5" -o "$d.v.ply" ${CVT_ARGS:-}
  run "$BIN/bonnet-dirac-reconstruct" "$d.v.ply" -o "$d.vd.ply"
  run "$BIN/bonnet-area-calibrate" "$d.vd.ply" -o "$d.vf.ply"
  run "$BIN/bonnet-evaluate" "$d.r.ply" "$d.vf.ply" -o "$d.ve.json"
fi
python3 - "$d" "$s" <<'PY'
import json, os, sys
d, s = sys.argv[1:]
m = lambda p: json.load(open(p + ".manifest.json"))
e, rec = json.load(open(d + ".e.json")), m(d + ".d.ply")
row = {"shape": s, "relative_willmore": rec["quality"]["relative_willmore"],
       "willmore_target": rec["quality"]["willmore_target"],
       "steps": len(rec["quality"]["steps"]),
       "chamfer_l1": e["chamfer_l1"], "hausdorff": e["hausdorff"],
       "seconds": rec["wall_time_s"] + m(d + ".f.ply")["wall_time_s"]}
if os.path.exists(d + ".ve.json"):
    ve, trip = json.load(open(d + ".ve.json")), m(d + ".vd.ply")
    row.update({"trip_relative_willmore": trip["quality"]["relative_willmore"],
                "trip_steps": len(trip["quality"]["steps"]),
                "trip_accepted_steps": sum(st["accepted"] for st in trip["quality"]["steps"]),
                "trip_chamfer_l1": ve["chamfer_l1"], "trip_hausdorff": ve["hausdorff"],
                "trip_seconds": trip["wall_time_s"] + m(d + ".vf.ply")["wall_time_s"]})
json.dump(row, open(d + ".json", "w"))
PY
