#!/usr/bin/env bash
# Fidelity on folded, limb-free genus-0 surfaces (the generated "sulcal" class: a sphere
# displaced by band-limited noise of degrees 10..24, 10k vertices): reconstruction directly
# from the aligned parameterization with the original h (asserted: r.W/W <= 0.01, CD-L1 <=
# 0.25 % after calibration), and the full round trip through the L = 2, P = 32 tensor
# (asserted: the issue's CD-L1 <= 0.75 % and Hausdorff <= 3 %; the figures are in
# docs/results.md#the-density-fit). Each member goes through reconstruct_one.sh.
# Prints a table. --direct-only skips the round trip.
# usage: test_folded.sh BIN_DIR [MEMBERS] [--direct-only]
set -u
BIN=$1 N=${2:-3} ONLY=${3:-}
here=$(dirname "$0")
. "$here/lib.sh"
"$BIN/bonnet-generate-family" -o "$T/raw" --classes sulcal --per-class "$N" --level 6 \
  --sulcal-amplitude 0.09 2>/dev/null || bad "generate"
direct=0
[ "$ONLY" = --direct-only ] && direct=1
printf "%-11s %7s %9s %9s %9s | %9s %9s %8s\n" shape "W" "r.W/W" "CD-L1 %" "time s" \
  "trip CD %" "trip H %" "trip s"
for f in "$T"/raw/*.off; do
  s=$(basename "$f" .off)
  DIRECT_ONLY=$direct bash "$here/reconstruct_one.sh" "$BIN" "$T" "$f" 10000 ||
    { bad "$s: a stage failed"; continue; }
  python3 - "$T/$s.json" <<'PY' && ok || bad "$s: targets missed"
import json, sys
r = json.load(open(sys.argv[1]))
trip = "%9s %9s %8s" % ("-", "-", "-")
if "trip_chamfer_l1" in r:
    trip = "%9.3f %9.2f %8.1f" % (100 * r["trip_chamfer_l1"], 100 * r["trip_hausdorff"],
                                  r["trip_seconds"])
print("%-11s %7.0f %9.4f %9.3f %9.1f | %s" % (r["shape"], r["willmore_target"],
      r["relative_willmore"], 100 * r["chamfer_l1"], r["seconds"], trip))
ok = r["relative_willmore"] <= 0.01 and r["chamfer_l1"] <= 0.0025
if "trip_chamfer_l1" in r:
    ok = ok and r["trip_chamfer_l1"] <= 0.0075 and r["trip_hausdorff"] <= 0.03
sys.exit(0 if ok else 1)
PY
done
report
