#!/usr/bin/env bash
# The make DAG reruns exactly what changed: a second make is a no-op, touching or rewriting
# an input with the same bytes reruns nothing, a params change reruns that stage and what
# follows (nothing upstream), an input edit reruns only that shape's chain; two makes in one
# work directory at once both finish with consistent outputs.
# usage: test_make_dag.sh REPO_ROOT BIN_DIR MESH_DIR
set -u
ROOT=$1 BIN=$2 MESHES=$3
. "$(dirname "$0")/../stages/lib.sh"
mkdir -p "$T/raw" "$T/params"
cp "$MESHES/hand.off" "$MESHES/mushroom.off" "$T/raw/"
cp "$ROOT"/pipelines/params/*.json "$T/params/"
echo '{"target_vertices": 800}' >"$T/params/remesh.json"
run() { make -s -C "$ROOT" -f Makefile.pipeline DATASET="$T/raw" WORK="$T/work" PARAMS="$T/params" BIN="$BIN" "$@" align 2>&1; }
stages_run() { grep -E '^\[(remesh|conformal-map|align)\]' | sed 's/ [0-9.]* s$//' | sort | tr '\n' ' '; }

t0=$(date +%s%N)
out=$(run -j2) || bad "first make failed: $out"
ms=$((($(date +%s%N) - t0) / 1000000))
[ -s "$T/work/align/hand.ply" ] && [ -s "$T/work/align/mushroom.ply" ] && ok || bad "outputs missing"

# A make -j2 SIGKILLed with all its stages (its process group) at a random moment, three
# times from scratch: the next make runs exactly the outputs that were not complete, and the
# end result is byte for byte the uninterrupted run's.
RANDOM=35
complete() {  # the outputs of $1 that are there with a manifest that agrees with them
  for f in "$1"/{remesh,conformal-map,align}/*.ply; do
    [ -e "$f.manifest.json" ] && manifests_agree "$f" 2>/dev/null && echo "$f"
  done | sort
}
for k in 1 2 3; do
  rm -rf "$T/workk"
  setsid make -s -C "$ROOT" -f Makefile.pipeline DATASET="$T/raw" WORK="$T/workk" PARAMS="$T/params" \
    BIN="$BIN" -j2 align >/dev/null 2>&1 &
  pid=$!
  delay=$((RANDOM % (ms + 1)))
  sleep "$(printf '%d.%03d' $((delay / 1000)) $((delay % 1000)))"
  kill -9 -- -"$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  after=$(complete "$T/workk")
  # What the next make must run: every output not complete now (sorted as stages_run does).
  missing=$(for s in remesh conformal-map align; do for m in hand mushroom; do
    grep -qx "$T/workk/$s/$m.ply" <<<"$after" || echo "[$s] $m"; done; done | sort | tr '\n' ' ')
  [ -n "${VERBOSE:-}" ] && echo "kill $k after $delay ms: missing $missing"
  got=$(make -s -C "$ROOT" -f Makefile.pipeline DATASET="$T/raw" WORK="$T/workk" PARAMS="$T/params" \
    BIN="$BIN" -j2 align 2>&1 | stages_run)
  [ "$got" = "$missing" ] && ok || bad "kill $k after $delay ms: ran '$got', missing was '$missing'"
  for f in {remesh,conformal-map,align}/{hand,mushroom}.ply; do
    cmp -s "$T/work/$f" "$T/workk/$f" || bad "kill $k after $delay ms: $f differs"
  done
  [ -z "$(find "$T/workk" -name '*.tmp.*')" ] && ok || bad "kill $k: temporaries left after the rerun"
done

[ -z "$(run | stages_run)" ] && ok || bad "second make not a no-op"

# A deleted output is rebuilt; it comes back byte-identical, so nothing after it reruns.
rm -f "$T/work/conformal-map/hand.ply" "$T/work/conformal-map/hand.ply.manifest.json"
got=$(run | stages_run)
[ "$got" = "[conformal-map] hand " ] && ok || bad "deleted output: reran '$got'"

touch "$T/raw/hand.off"
cp "$T/raw/mushroom.off" "$T/m.off" && cp "$T/m.off" "$T/raw/mushroom.off"
got=$(run | stages_run)
[ -z "$got" ] && ok || bad "touch / identical rewrite reran: $got"

# A params change reruns that stage and what follows; a disk output that comes out
# byte-identical (correction passes only concern the sphere) stops the rerun there.
echo '{"domain": "auto", "method": "flash", "correction_passes": 3}' >"$T/params/conformal-map.json"
got=$(run | stages_run)
[ "$got" = "[align] hand [conformal-map] hand [conformal-map] mushroom " ] && ok \
  || bad "conformal-map params change reran: '$got'"
# ALIGN_ROTATION realigns every shape, and so does taking it away.
got=$(run ALIGN_ROTATION=willmore | stages_run)
[ "$got" = "[align] hand [align] mushroom " ] && ok || bad "ALIGN_ROTATION=willmore reran: '$got'"
grep -q '"rotation": "willmore"' "$T/work/align/hand.ply.manifest.json" && ok || bad "not aligned by the Willmore frame"
got=$(run | stages_run)
[ "$got" = "[align] hand [align] mushroom " ] && ok || bad "ALIGN_ROTATION dropped reran: '$got'"
echo '{"mode": "none"}' >"$T/params/align.json"
got=$(run | stages_run)
[ "$got" = "[align] hand [align] mushroom " ] && ok || bad "align params change reran: '$got'"

# Same mesh, different bytes: remesh reruns, writes identical output, nothing downstream.
echo "# a comment" >>"$T/raw/hand.off"
got=$(run | stages_run)
[ "$got" = "[remesh] hand " ] && ok || bad "comment edit reran: '$got'"

# A real edit of one shape reruns only its chain.
python3 - "$T/raw/hand.off" <<'PY'
import sys
p = sys.argv[1]; lines = open(p).read().split("\n")
i = next(k for k in range(2, len(lines)) if len(lines[k].split()) >= 3)  # first vertex
x = lines[i].split(); x[0] = str(float(x[0]) + 1e-3); lines[i] = " ".join(x)
open(p, "w").write("\n".join(lines))
PY
got=$(run | stages_run)
[ "$got" = "[align] hand [conformal-map] hand [remesh] hand " ] && ok || bad "edit reran: '$got'"

# SIGKILL in the middle of a stage: nothing half-written is taken as up to date, and the
# next make finishes the job (and clears the stale temporary a kill during the write leaves).
rm -f "$T/work/remesh/mushroom.ply" "$T/work/remesh/mushroom.ply.manifest.json"
run >/dev/null 2>&1 &
mk=$!
# The pattern names this test's own work dir: other tests may run bonnet-remesh beside it.
# (Killed when first seen: the run takes a few tenths of a second.)
kill_stage remesh ".*$T/raw/mushroom" 100 || bad "mushroom's remesh was never seen running"
wait $mk
[ ! -e "$T/work/remesh/mushroom.ply" ] && ok || bad "killed stage left an output"
echo "partial" >"$T/work/remesh/mushroom.ply.tmp.99999"
run >/dev/null || bad "rerun after kill failed"
[ -s "$T/work/remesh/mushroom.ply" ] && [ -s "$T/work/align/mushroom.ply" ] && ok || bad "not recovered"
ls "$T/work/remesh/"*.tmp.* >/dev/null 2>&1 && bad "stale temporary kept" || ok
python3 - "$T/work/remesh/mushroom.ply" <<'PY' && ok || bad "manifest does not match output"
import hashlib, json, sys
m = json.load(open(sys.argv[1] + ".manifest.json"))
assert m["outputs"][0]["sha256"] == hashlib.sha256(open(sys.argv[1], "rb").read()).hexdigest()
PY

# Two makes in one work directory (a second terminal, a Slurm job beside a local run) take
# turns per output: while another run holds an output's lock, make waits and leaves that run's
# temporary alone; then it clears it and runs. And two makes started together both finish with
# consistent outputs.
rm -f "$T/work/conformal-map/hand.ply" "$T/work/conformal-map/hand.ply.manifest.json"
mkdir -p "$T/work/.locks/conformal-map"
echo "other run" >"$T/work/conformal-map/hand.ply.tmp.77777"
flock "$T/work/.locks/conformal-map/hand.ply.lock" sleep 3 &
holder=$!
sleep 0.5
run >"$T/par0" &
waiter=$!
sleep 1.5
[ -e "$T/work/conformal-map/hand.ply.tmp.77777" ] && [ ! -e "$T/work/conformal-map/hand.ply" ] && ok ||
  bad "make did not wait for the output's lock"
wait $holder
wait $waiter && [ -s "$T/work/conformal-map/hand.ply" ] && [ ! -e "$T/work/conformal-map/hand.ply.tmp.77777" ] &&
  ok || bad "after the lock: $(cat "$T/par0")"
rm -rf "$T/work/conformal-map" "$T/work/align"
run >"$T/par1" & p1=$!
run >"$T/par2" & p2=$!
wait $p1 && wait $p2 && ok || bad "two makes at once: $(cat "$T/par1" "$T/par2" | tail -4)"
[ -z "$(find "$T/work" -name '*.tmp.*')" ] && manifests_agree "$T/work" && ok ||
  bad "two makes at once left temporaries or a manifest that disagrees"

# A failing shape fails its target; make -k still builds the others.
cp "$MESHES/elephant.off" "$T/raw/"
run -k >"$T/log"; rc=$?
[ "$rc" -ne 0 ] && ok || bad "failing shape did not fail make"
grep -q "genus 3" "$T/log" && ok || bad "stage message not shown: $(tail -3 "$T/log")"
# One line per failure naming the log, and the summary at the end.
grep -q "^\[conformal-map\] elephant FAILED (exit 3), log: .*logs/conformal-map/elephant.ply.log" "$T/log" &&
  ok || bad "failure line: $(cat "$T/log")"
grep -q "^summary: 1 ran (remesh 1), 1 failed" "$T/log" &&
  ok || bad "summary line: $(tail -3 "$T/log")"
# V=1 prints the commands; without it no command line shows.
rm -f "$T/work/align/hand.ply"
run -k V=1 | grep -q "bonnet-align .*hand" && ok || bad "V=1 shows no command"
rm -f "$T/work/align/hand.ply"
run -k | grep -q "bonnet-align" && bad "a command line was printed without V=1" || ok
[ ! -e "$T/work/conformal-map/elephant.ply" ] && [ -s "$T/work/remesh/elephant.ply" ] && ok || bad "elephant outputs"
make -s -C "$ROOT" -f Makefile.pipeline DATASET="$T/raw" WORK="$T/work" summary >"$T/summary" 2>&1
[ $? -ne 0 ] && grep -q "elephant conformal-map: .*genus 3" "$T/summary" && ok || bad "summary: $(cat "$T/summary")"
grep -qE "^hand +ok +ok +ok" "$T/summary" && ok || bad "summary rows: $(cat "$T/summary")"

# Cortical-surface formats go through the DAG like the others: a FreeSurfer surface keeps
# its whole name (lh.pial), GIFTI and gzipped GIFTI lose the extension.
mkdir -p "$T/raw2"
python3 - "$MESHES/hand.off" "$T/raw2" <<'PY'
import gzip, struct, sys
src, out = sys.argv[1:]
tok = [t for l in open(src) for t in l.split("#")[0].split()]
nv, nf = int(tok[1]), int(tok[2])
v = [float(x) for x in tok[4:4 + 3 * nv]]
f, i = [], 4 + 3 * nv
for _ in range(nf):
    f += [int(x) for x in tok[i + 1:i + 4]]; i += 4
with open(out + "/lh.pial", "wb") as o:
    o.write(b"\xff\xff\xfe" + b"created by test_make_dag\n\n" + struct.pack(">ii", nv, nf))
    o.write(struct.pack(">%df" % len(v), *v) + struct.pack(">%di" % len(f), *f))
def arr(intent, kind, rows, vals):
    return ('<DataArray Intent="%s" DataType="%s" ArrayIndexingOrder="RowMajorOrder" '
            'Dimensionality="2" Dim0="%d" Dim1="3" Encoding="ASCII" Endian="LittleEndian">'
            '<Data>%s</Data></DataArray>' % (intent, kind, rows, " ".join(map(str, vals))))
xml = ('<?xml version="1.0"?><GIFTI Version="1.0">' + arr("NIFTI_INTENT_POINTSET", "NIFTI_TYPE_FLOAT32", nv, v)
       + arr("NIFTI_INTENT_TRIANGLE", "NIFTI_TYPE_INT32", nf, f) + "</GIFTI>")
open(out + "/g.gii", "w").write(xml)
with gzip.open(out + "/z.gii.gz", "wt") as o:
    o.write(xml)
PY
make -s -C "$ROOT" -f Makefile.pipeline DATASET="$T/raw2" WORK="$T/work2" PARAMS="$T/params" BIN="$BIN" remesh >"$T/log2" 2>&1 &&
  [ -s "$T/work2/remesh/lh.pial.ply" ] && [ -s "$T/work2/remesh/g.ply" ] && [ -s "$T/work2/remesh/z.ply" ] &&
  ok || bad "FreeSurfer / GIFTI shapes: $(cat "$T/log2")"

# The density-scaling application: m = 0.5 beside the round trip (m = 1), evaluated, a contact
# sheet, and the report's table; the vertex count within 10 % of m times the remesh's.
make -s -C "$ROOT" -f Makefile.pipeline DATASET="$T/raw" WORK="$T/work" PARAMS="$T/params" BIN="$BIN" \
  DENSITY_SHAPES=mushroom DENSITY_SCALES="0.5 1" density >"$T/log3" 2>&1 &&
  python3 "$ROOT/pipelines/report.py" --work "$T/work" --out "$T/density.md" mushroom &&
  [ -s "$T/work/render/mushroom.density.png" ] && [ -s "$T/work/evaluate-density/mushroom-m0.5.json" ] &&
  [ ! -e "$T/work/cvt-density/mushroom-m1.ply" ] &&
  grep -q "^| mushroom | 0.5 | 400 |" "$T/density.md" && grep -q "mushroom.density.png" "$T/density.md" &&
  python3 - "$T/work" <<'PY' && ok || bad "density application: $(tail -5 "$T/log3")"
import json, sys
w = sys.argv[1]
v = json.load(open(w + "/cvt-density/mushroom-m0.5.ply.manifest.json"))["quality"]["vertices"]
assert abs(v / 400 - 1) < 0.1, v
ev = json.load(open(w + "/evaluate-density/mushroom-m0.5.json"))
assert ev["chamfer_l1"] < 0.05, ev
PY

# What make would run on the pair (make -n: nothing is run).
mkdir -p "$T/pair" && cp "$MESHES/cow.off" "$MESHES/bull.off" "$T/pair/"
dry() { make -n -C "$ROOT" -f Makefile.pipeline DATASET="$T/pair" WORK="$T/workp" PARAMS="$T/params" \
  BIN="$BIN" "$@" 2>&1; }

# ALIGN_REFERENCE registers the canonical alignment only: the landmark alignment of the
# interpolation does not wait for the reference's aligned map.
out=$(dry ALIGN_REFERENCE=cow "$T/workp/align-landmarks/bull.ply") &&
  grep -q "bonnet-align .*--mode landmarks" <<<"$out" && ! grep -q "workp/align/cow.ply" <<<"$out" &&
  ok || bad "the landmark alignment depends on ALIGN_REFERENCE's map"

# report-inputs (run-example makes the report last) runs the stages `all` runs, not the report.
stage_calls() { grep -o 'bonnet-[a-z-]* [^ ]*' | sort; }
all_calls=$(dry all | stage_calls) inputs=$(dry report-inputs)
[ -n "$all_calls" ] && [ "$(stage_calls <<<"$inputs")" = "$all_calls" ] &&
  ! grep -q "pipelines/report.py" <<<"$inputs" && ok || bad "report-inputs differs from all"

report
