#!/usr/bin/env bash
# Fidelity on folded, limb-free genus-0 surfaces (the generated "sulcal" class: a sphere
# displaced by band-limited noise of degrees 10..24, 10k vertices): reconstruction directly
# from the aligned parameterization with the original h (asserted: r.W/W <= 0.01, CD-L1 <=
# 0.25 % after calibration), and with --round-trip also the full round trip through the
# L = 2, P = 32 tensor (measured only: it misses its targets, docs/results.md). Prints a table.
# usage: test_folded.sh BIN_DIR [MEMBERS] [--round-trip]
set -u
BIN=$1 N=${2:-3} TRIP=${3:-}
. "$(dirname "$0")/lib.sh"
"$BIN/bonnet-generate-family" -o "$T/raw" --classes sulcal --per-class "$N" --level 6 \
  --sulcal-amplitude 0.09 2>/dev/null || bad "generate"
printf "%-11s %7s %9s %9s %9s | %9s %9s %8s\n" shape "W" "r.W/W" "CD-L1 %" "time s" \
  "trip CD %" "trip H %" "trip s"
for f in "$T"/raw/*.off; do
  s=$(basename "$f" .off) d=$T/$s
  "$BIN/bonnet-remesh" "$f" -o "$d.r.ply" --target-vertices 10000 --quiet &&
    "$BIN/bonnet-conformal-map" "$d.r.ply" -o "$d.c.ply" --quiet &&
    "$BIN/bonnet-align" "$d.c.ply" --surface "$d.r.ply" -o "$d.a.ply" --quiet &&
    "$BIN/bonnet-dirac-reconstruct" "$d.a.ply" --target-surface "$d.r.ply" -o "$d.d.ply" --quiet &&
    "$BIN/bonnet-area-calibrate" "$d.d.ply" -o "$d.f.ply" --quiet &&
    "$BIN/bonnet-evaluate" "$d.r.ply" "$d.f.ply" -o "$d.e.json" --quiet || { bad "$s: a stage failed"; continue; }
  [ "$TRIP" = --round-trip ] &&
    { "$BIN/bonnet-rasterize-to-icosphere" "$d.r.ply" "$d.a.ply" -o "$d.h5" --quiet &&
    "$BIN/bonnet-cvt" "$d.h5" -o "$d.v.ply" --quiet &&
    "$BIN/bonnet-dirac-reconstruct" "$d.v.ply" -o "$d.vd.ply" --quiet &&
    "$BIN/bonnet-area-calibrate" "$d.vd.ply" -o "$d.vf.ply" --quiet &&
    "$BIN/bonnet-evaluate" "$d.r.ply" "$d.vf.ply" -o "$d.ve.json" --quiet || bad "$s: round trip failed"; }
  python3 - "$d" "$s" <<'PY' && ok || bad "$s: targets missed"
import json, sys
d, s = sys.argv[1:]
q = lambda p: json.load(open(p + ".manifest.json"))["quality"]
import os
rec, e = q(d + ".d.ply"), json.load(open(d + ".e.json"))
t = sum(x["seconds"] for x in rec["steps"]) + q(d + ".f.ply")["seconds"]
trip = "%9s %9s %8s" % ("-", "-", "-")
if os.path.exists(d + ".ve.json"):
    ve, tq = json.load(open(d + ".ve.json")), q(d + ".vd.ply")
    tt = sum(x["seconds"] for x in tq["steps"]) + q(d + ".vf.ply")["seconds"]
    trip = "%9.3f %9.2f %8.1f" % (100 * ve["chamfer_l1"], 100 * ve["hausdorff"], tt)
print("%-11s %7.0f %9.4f %9.3f %9.1f | %s" % (s, rec["willmore_target"],
      rec["relative_willmore"], 100 * e["chamfer_l1"], t, trip))
ok = rec["relative_willmore"] <= 0.01 and e["chamfer_l1"] <= 0.0025
sys.exit(0 if ok else 1)
PY
done
report
