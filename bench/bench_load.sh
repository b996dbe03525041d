#!/usr/bin/env bash
# Load: a generated dataset of SHAPES meshes (five classes, random poses), 5 % of them broken
# on purpose (bench/load_inputs.py: cut, NaN, empty, non-manifold, bad index, garbage, genus 1,
# disconnected), through the DAG twice: `make -k -j JOBS roundtrip`, and the localhost Slurm
# cluster (pipelines/slurm/submit.sh, every per-shape stage). Each time: every valid shape has
# every output with a manifest that agrees with it, every broken one is named once among the
# failures and nowhere else, no temporary is left, and a second pass has nothing to do but
# the broken shapes. Prints the figures; exits 1 if any of that fails.
# usage: bench/bench_load.sh [SHAPES=500] [JOBS=2] [OUT=build/bench-load]
#        (RUNS="make slurm" by default; RUNS=make or RUNS=slurm for one of them)
set -u
ROOT=$(cd "$(dirname "$0")/.." && pwd)
N=${1:-500} JOBS=${2:-2} OUT=${3:-$ROOT/build/bench-load}
. "$ROOT/tests/stages/lib.sh"
export GLOG_minloglevel=2
rm -rf "$OUT" && mkdir -p "$OUT/params"
# A copy of the binaries: a rebuild while the bench runs would make every output stale.
cp -r "${BIN:-$ROOT/build/bin}" "$OUT/bin" && BIN=$OUT/bin
"$BIN/bonnet-generate-family" -o "$OUT/raw" --per-class $((N / 5)) --level 3 --seed 7 \
  --classes elongated,flattened,four-lobed,folded,sulcal --random-pose 2>/dev/null ||
  { echo "generate failed" >&2; exit 1; }
python3 "$ROOT/bench/load_inputs.py" "$OUT/raw" --fraction 0.05 --seed 7 >"$OUT/broken.txt"
cp "$ROOT"/pipelines/params/*.json "$OUT/params/"
echo '{"target_vertices": 500}' >"$OUT/params/remesh.json"
echo '{"color": "h", "size": "160x160"}' >"$OUT/params/render.json"
echo "load: $(ls "$OUT/raw" | wc -l) inputs, $(wc -l <"$OUT/broken.txt") broken ($(cut -d' ' -f2 "$OUT/broken.txt" | sort | uniq -c | tr -s ' ' | tr '\n' ','))"

# check WORK COLUMNS: the summary's table and failures against broken.txt; manifests; temps.
check() {
  local work=$1 cols=$2
  make -s -C "$ROOT" -f Makefile.pipeline DATASET="$OUT/raw" WORK="$work" summary >"$work.summary" 2>&1
  python3 - "$work.summary" "$OUT/broken.txt" "$cols" <<'PY' && ok || bad "$work: $(tail -3 "$work.summary")"
import sys
table, broken, cols = open(sys.argv[1]).read(), sys.argv[2], int(sys.argv[3])
bad = {l.split()[0] for l in open(broken)}
rows, failures = table.split("\nfailures:\n") if "\nfailures:\n" in table else (table, "")
named = [l.split()[0] for l in failures.splitlines() if l.startswith("  ")]
assert sorted(named) == sorted(bad), ("named", sorted(set(named) ^ bad), len(named))
lost = [l.split()[0] for l in rows.splitlines()[1:]
        if l.split()[0] not in bad and l.split()[1:1 + cols] != ["ok"] * cols]
assert not lost, ("valid shapes with missing outputs", lost[:5], len(lost))
PY
  manifests_agree "$work" && ok || bad "$work: a manifest disagrees with its files"
  [ -z "$(find "$work" -name '*.tmp.*' | head -1)" ] && ok || bad "$work: temporaries left"
}

RUNS=${RUNS:-make slurm}
# ---- make -k -j JOBS roundtrip (remesh ... evaluate: 8 stages per shape) ----
if [[ " $RUNS " == *" make "* ]]; then
mk=(make -s -k -C "$ROOT" -f Makefile.pipeline DATASET="$OUT/raw" WORK="$OUT/make"
  PARAMS="$OUT/params" BIN="$BIN" -j "$JOBS" roundtrip)
/usr/bin/time -f "%e %M" -o "$OUT/make.time" "${mk[@]}" >"$OUT/make.log" 2>&1
read -r wall rss < <(tail -1 "$OUT/make.time")
echo "make -j$JOBS roundtrip: $wall s wall, $(awk -v w="$wall" -v n="$N" 'BEGIN{printf "%.2f", w / n}') s per shape, peak RSS of one stage $((rss / 1024)) MiB; $(grep '^summary:' "$OUT/make.log")"
check "$OUT/make" 8
again=$("${mk[@]}" 2>&1 | grep '^summary:')
echo "make, second pass: $again"
grep -q "^summary: 0 ran .*, $(wc -l <"$OUT/broken.txt") failed" <<<"$again" && ok || bad "second make pass: $again"
fi

# ---- the localhost Slurm cluster (every per-shape stage: 11 per shape) ----
if [[ " $RUNS " == *" slurm "* ]]; then
  CLUSTER=$OUT/cluster
  trap 'bash "$ROOT/pipelines/slurm/local-cluster.sh" stop "$CLUSTER"' EXIT
  bash "$ROOT/pipelines/slurm/local-cluster.sh" start "$CLUSTER" >/dev/null || { bad "cluster did not start"; report; exit 1; }
  export SLURM_CONF=$CLUSTER/slurm.conf
  vars=(DATASET="$OUT/raw" WORK="$OUT/slurm" PARAMS="$OUT/params" BIN="$BIN")
  t0=$(date +%s)
  bash "$ROOT/pipelines/slurm/submit.sh" "${vars[@]}" >"$OUT/submit.out" 2>&1 || bad "submit: $(tail -3 "$OUT/submit.out")"
  t1=$(date +%s)
  until slurm_queue_empty; do sleep 5; done
  t2=$(date +%s)
  tasks=$(ls "$OUT"/slurm/logs/slurm/*.out | wc -l)
  echo "slurm: submit $((t1 - t0)) s, jobs $((t2 - t1)) s ($tasks task logs), $(awk -v w=$((t2 - t0)) -v n="$N" 'BEGIN{printf "%.2f", w / n}') s per shape"
  check "$OUT/slurm" 10
  bash "$ROOT/pipelines/slurm/submit.sh" "${vars[@]}" >"$OUT/submit2.out" 2>&1
  again=$(grep -o "[0-9]* shape(s) out of date" "$OUT/submit2.out")
  echo "slurm, resubmission: $again"
  [ "$again" = "$(wc -l <"$OUT/broken.txt") shape(s) out of date" ] && ok || bad "resubmission: $(head -2 "$OUT/submit2.out")"
  until slurm_queue_empty; do sleep 5; done
fi
report
