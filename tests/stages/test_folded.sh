#!/usr/bin/env bash
# Fidelity on folded, limb-free genus-0 surfaces at 10k vertices, reconstructed directly from
# the aligned parameterization with the original h (dirac-reconstruct --target-surface,
# area-calibrate) and through the full round trip of the L = 2, P = 32 tensor. Each member
# goes through reconstruct_one.sh. Prints a table. --direct-only skips the round trip.
#   sulcal: a sphere displaced by band-limited noise of degrees 10..24; asserted: direct r.W/W
#     <= 0.01 and CD-L1 <= 0.25 %, round trip CD-L1 <= 0.75 % and Hausdorff <= 3 %
#     (docs/results.md#the-density-fit).
#   cortex: narrow, deep sulci whose walls nearly touch (docs/results.md#cortex-hard-folds-the-
#     generated-cortex-class-issue-36), remeshed with the folded datasets' setting
#     --pin-min-slot 1; asserted, issue 36's targets: direct CD-L1 <= 0.25 %, round trip
#     CD-L1 <= 0.5 % and Hausdorff <= 3 % in at most 30 accepted steps.
# usage: test_folded.sh BIN_DIR [MEMBERS] [sulcal|cortex] [--direct-only]
set -u
BIN=$1 N=${2:-3} CLASS=${3:-sulcal} ONLY=${4:-}
here=$(dirname "$0")
. "$here/lib.sh"
case $CLASS in
  sulcal) gen=(--sulcal-amplitude 0.09) ;;
  cortex) gen=(--seed 1) && export REMESH_ARGS="--pin-min-slot 1" ;;
  *) echo "test_folded: unknown class $CLASS" >&2 && exit 2 ;;
esac
"$BIN/bonnet-generate-family" -o "$T/raw" --classes "$CLASS" --per-class "$N" --level 6 \
  "${gen[@]}" 2>/dev/null || bad "generate"
direct=0
[ "$ONLY" = --direct-only ] && direct=1
printf "%-11s %7s %9s %9s %9s | %9s %9s %6s %8s\n" shape "W" "r.W/W" "CD-L1 %" "time s" \
  "trip CD %" "trip H %" "steps" "trip s"
for f in "$T"/raw/*.off; do
  s=$(basename "$f" .off)
  DIRECT_ONLY=$direct bash "$here/reconstruct_one.sh" "$BIN" "$T" "$f" 10000 ||
    { bad "$s: a stage failed"; continue; }
  python3 - "$T/$s.json" "$CLASS" <<'PY' && ok || bad "$s: targets missed"
import json, sys
r, cls = json.load(open(sys.argv[1])), sys.argv[2]
trip = "%9s %9s %6s %8s" % ("-", "-", "-", "-")
if "trip_chamfer_l1" in r:
    trip = "%9.3f %9.2f %6d %8.1f" % (100 * r["trip_chamfer_l1"], 100 * r["trip_hausdorff"],
                                      r["trip_accepted_steps"], r["trip_seconds"])
print("%-11s %7.0f %9.4f %9.3f %9.1f | %s" % (r["shape"], r["willmore_target"],
      r["relative_willmore"], 100 * r["chamfer_l1"], r["seconds"], trip))
if cls == "sulcal":
    ok = r["relative_willmore"] <= 0.01 and r["chamfer_l1"] <= 0.0025
    if "trip_chamfer_l1" in r:
        ok = ok and r["trip_chamfer_l1"] <= 0.0075 and r["trip_hausdorff"] <= 0.03
else:
    ok = r["chamfer_l1"] <= 0.0025
    if "trip_chamfer_l1" in r:
        ok = ok and r["trip_chamfer_l1"] <= 0.005 and r["trip_hausdorff"] <= 0.03 and \
            r["trip_accepted_steps"] <= 30
sys.exit(0 if ok else 1)
PY
done
report
