#!/usr/bin/env bash
# The DAG through a real one-node Slurm on localhost (pipelines/slurm/local-cluster.sh):
# pipelines/slurm/submit.sh runs the round trip on three shapes plus one that must fail
# (elephant, genus 3: conformal-map exits 3), and one task is SIGKILLed while it runs; the
# others finish, only the failing and the killed shapes' chains stop, their later tasks are
# cancelled, a resubmission finds only those two stale and completes the killed one, and
# touching inputs without changing them makes nothing stale.
# usage: test_slurm.sh REPO BIN_DIR MESH_DIR
set -u
ROOT=$1
BIN=$2
MESHES=$3
. "$ROOT/tests/stages/lib.sh"
CLUSTER="$T/cluster"
trap 'bash "$ROOT/pipelines/slurm/local-cluster.sh" stop "$CLUSTER"; rm -rf "$T"' EXIT
bash "$ROOT/pipelines/slurm/local-cluster.sh" start "$CLUSTER" >/dev/null || { bad "cluster did not start"; report; exit 1; }
export SLURM_CONF=$CLUSTER/slurm.conf

mkdir -p "$T/raw" "$T/params"
for m in hand bunny00 nefertiti elephant; do cp "$MESHES/$m.off" "$T/raw/"; done
cp "$ROOT"/pipelines/params/*.json "$T/params/"
echo '{"target_vertices": 800}' >"$T/params/remesh.json"
echo '{"color": "h", "size": "200x200"}' >"$T/params/render.json"
echo '{"epochs": 1, "batch": 2, "val_split": 0}' >"$T/params/train-vae.json"
echo '{"mode": "random", "count": 2}' >"$T/params/sample.json"
vars=(DATASET="$T/raw" WORK="$T/work" PARAMS="$T/params" BIN="$BIN")

wait_idle() {  # until the queue is empty (at most $1 seconds)
  for _ in $(seq "$1"); do
    slurm_queue_empty && return 0
    sleep 1
  done
  return 1
}

bash "$ROOT/pipelines/slurm/submit.sh" --train "${vars[@]}" >"$T/submit.out" 2>&1 && ok || bad "submit: $(cat "$T/submit.out")"
# One running task killed as the OOM killer would (SIGKILL to its stage): nefertiti's
# reconstruction. Its chain stops like a failing shape's, and the resubmission below finds it.
# (The baseline row runs the same binary on the same CVT mesh with --operator vertex.)
kill_stage dirac-reconstruct "$T/work/cvt/nefertiti.ply -o $T/work/dirac-reconstruct/" 3000 && ok ||
  bad "nefertiti's dirac-reconstruct task was never seen running"
grep -q "train: job .* (afterok: [0-9]" "$T/submit.out" && ok || bad "no train job after the raster arrays: $(cat "$T/submit.out")"
grep -q "4 shape(s) out of date" "$T/submit.out" && ok || bad "stale shapes: $(cat "$T/submit.out")"
wait_idle 600 && ok || bad "jobs did not finish: $(squeue)"
[ ! -e "$T/work/dirac-reconstruct/nefertiti.ply" ] && [ ! -e "$T/work/evaluate/nefertiti.json" ] &&
  ok || bad "the killed task's shape went on"
for m in hand bunny00; do
  [ -f "$T/work/evaluate/$m.json" ] && [ -f "$T/work/render/$m.png" ] && [ -f "$T/work/render/$m.tensor.png" ] && ok || bad "$m: round trip outputs missing"
done
[ -f "$T/work/remesh/elephant.ply" ] && ok || bad "elephant remesh missing"
[ -e "$T/work/conformal-map/elephant.ply" ] && bad "elephant conformal-map should have failed" || ok
ls "$T"/work/logs/slurm/conformal-map_*.out >/dev/null 2>&1 && ok || bad "no per-task logs"
grep -l "genus 3" "$T"/work/logs/slurm/conformal-map_*.out >/dev/null 2>&1 && ok || bad "failure message not in the task log"
# The report waits (afterok) on every array, so the failure keeps it from running.
[ -e "$T/work/report/index.md" ] && bad "report ran despite a failed shape" || ok
# So does training (elephant has no tensor).
[ -e "$T/work/train-vae/curvature/model.pt" ] && bad "train ran despite a failed shape" || ok

# Resubmitting: only the failed shape and the killed one are stale; the killed one completes.
bash "$ROOT/pipelines/slurm/submit.sh" "${vars[@]}" >"$T/submit2.out" 2>&1
grep -q "2 shape(s) out of date: elephant nefertiti " "$T/submit2.out" && ok || bad "resubmit: $(cat "$T/submit2.out")"
wait_idle 300 || bad "second round did not finish"
[ -f "$T/work/evaluate/nefertiti.json" ] && [ -f "$T/work/render/nefertiti.png" ] && ok ||
  bad "the killed shape was not completed by the resubmission"
[ -z "$(find "$T/work" -name '*.tmp.*')" ] && manifests_agree "$T/work" && ok ||
  bad "temporaries or a disagreeing manifest after the resubmission"
# Without the failing shape everything is up to date and the report is built by make.
rm "$T/raw/elephant.off"
bash "$ROOT/pipelines/slurm/submit.sh" "${vars[@]}" >"$T/submit3.out" 2>&1
grep -q "everything is up to date" "$T/submit3.out" && ok || bad "third submit: $(cat "$T/submit3.out")"
# Touched without a change, inputs and parameters leave it so (make -q called every shape
# stale here while make had nothing to do).
touch "$T"/raw/*.off "$T"/params/*.json
bash "$ROOT/pipelines/slurm/submit.sh" "${vars[@]}" >"$T/submit3b.out" 2>&1
grep -q "everything is up to date" "$T/submit3b.out" && ok || bad "after touch: $(cat "$T/submit3b.out")"
# With --train, the model (on the two sphere shapes) and the generated meshes follow as jobs.
bash "$ROOT/pipelines/slurm/submit.sh" --train "${vars[@]}" >"$T/submit4.out" 2>&1
grep -q "train: job .* (afterok: none)" "$T/submit4.out" && ok || bad "fourth submit: $(cat "$T/submit4.out")"
wait_idle 300 || bad "training jobs did not finish"
[ -f "$T/work/train-vae/curvature/model.pt" ] && [ -f "$T/work/render/samples-curvature.png" ] && ok ||
  bad "train/generate jobs: $(cat "$T"/work/logs/slurm/train_*.out "$T"/work/logs/slurm/generate_*.out 2>&1 | tail -5)"
report
