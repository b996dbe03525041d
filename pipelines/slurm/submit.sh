#!/usr/bin/env bash
# Submits the Makefile.pipeline DAG to Slurm: one job array per per-shape stage over the
# shapes that have anything out of date, chained task by task with --dependency=aftercorr
# (task i of a stage starts when task i of the previous stage succeeded; a failing shape
# stops only its own chain), then the all-shapes report with --dependency=afterok on every
# array. Arrays longer than the cluster's MaxArraySize are split into chunks. Each task runs
# `make <that shape's output>`, so the content stamps still decide what really runs; logs go
# to WORK/logs/slurm/<stage>_<job>_<task>.out.
#
# With --train, training (`make train`, one job) follows with --dependency=afterok on every
# rasterize array (so a shape that failed before its tensor keeps the model from training on
# an incomplete set), then `make generate` (samples -> meshes -> contact sheet) afterok on it.
#
# usage: pipelines/slurm/submit.sh [--train] [make variables: DATASET=... WORK=... PARAMS=...
#        FULL=1 MODELS=...] [-- sbatch options for every job, e.g. -- --partition=cpu]
# Prints the job ids; `squeue`, `sacct` and WORK/logs/slurm/ show progress.
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
vars=() sbatch_opts=() train=0
while [ $# -gt 0 ]; do
  if [ "$1" = "--train" ]; then train=1; shift; continue; fi
  if [ "$1" = "--" ]; then shift; sbatch_opts=("$@"); break; fi
  vars+=("$1"); shift
done
mk() { make -s -C "$repo" -f Makefile.pipeline "${vars[@]}" "$@"; }
work=$(mk print-WORK)
case $work in /*) ;; *) work=$repo/$work ;; esac
vars+=("WORK=$work")

# The stages in DAG order: name and output pattern (relative to WORK), from the DAG's table.
read -r -a stages <<<"$(mk print-SHAPE_PATTERNS)"

# Shared stamps (parameters, binaries) are refreshed here once, so concurrent tasks only ever
# write their own shape's stamps.
mk stamps
mkdir -p "$work/logs/slurm"
list=$work/logs/slurm/shapes.$$.txt
: >"$list"
# A shape is stale when make would run any of its stages (STALE_CHECK=1 says which without
# running them; not make -q, which an input touched without a change fools) or cannot tell.
for shape in $(mk print-SHAPES); do
  targets=()
  for s in "${stages[@]}"; do
    target=$work/${s#*:}
    targets+=("${target//%/$shape}")
  done
  out=$(mk STALE_CHECK=1 "${targets[@]}" 2>&1) && ! grep -q '^stale: ' <<<"$out" ||
    echo "$shape" >>"$list"
done
n=$(wc -l <"$list")
if [ "$n" -eq 0 ] && [ "$train" -eq 0 ]; then
  echo "submit: everything is up to date"
  exit 0
fi
max=$(scontrol show config 2>/dev/null | awk '/^MaxArraySize/ {print $3}')
max=${max:-1001}
chunk=$((max - 1))
echo "submit: $n shape(s) out of date: $(tr '\n' ' ' <"$list")(arrays of at most $chunk)"

all_jobs=() raster_jobs=()
for ((offset = 0; offset < n; offset += chunk)); do
  size=$((n - offset < chunk ? n - offset : chunk))
  previous=""
  for s in "${stages[@]}"; do
    name=${s%%:*} pattern=$work/${s#*:}
    dep=()
    [ -n "$previous" ] && dep=(--dependency=aftercorr:$previous --kill-on-invalid-dep=yes)
    id=$(sbatch --parsable --job-name="bonnet-$name" --array=0-$((size - 1)) \
      --output="$work/logs/slurm/${name}_%A_%a.out" "${dep[@]}" "${sbatch_opts[@]}" \
      "$repo/pipelines/slurm/task.sh" "$repo" "$list" "$offset" "$pattern" "${vars[@]}")
    id=${id%%;*}
    echo "submit: $name (shapes $offset..$((offset + size - 1))): job $id"
    previous=$id
    all_jobs+=("$id")
    [ "$name" = rasterize ] && raster_jobs+=("$id")
  done
done
if [ ${#all_jobs[@]} -gt 0 ]; then
deps=$(IFS=:; echo "${all_jobs[*]}")
id=$(sbatch --parsable --job-name=bonnet-report --dependency=afterok:$deps --kill-on-invalid-dep=yes \
  --output="$work/logs/slurm/report_%j.out" "${sbatch_opts[@]}" \
  --wrap "cd '$repo' && make -f Makefile.pipeline ${vars[*]} report")
echo "submit: report: job ${id%%;*}"
else
  echo "submit: every shape is up to date"
fi
if [ "$train" -eq 1 ]; then
  rdeps=$(IFS=:; echo "${raster_jobs[*]}")
  dep=()
  [ -n "$rdeps" ] && dep=(--dependency=afterok:$rdeps --kill-on-invalid-dep=yes)
  id=$(sbatch --parsable --job-name=bonnet-train "${dep[@]}" \
    --output="$work/logs/slurm/train_%j.out" "${sbatch_opts[@]}" \
    --wrap "cd '$repo' && make -f Makefile.pipeline ${vars[*]} train")
  echo "submit: train: job ${id%%;*} (afterok: ${rdeps:-none})"
  id=$(sbatch --parsable --job-name=bonnet-generate --dependency=afterok:${id%%;*} --kill-on-invalid-dep=yes \
    --output="$work/logs/slurm/generate_%j.out" "${sbatch_opts[@]}" \
    --wrap "cd '$repo' && make -f Makefile.pipeline ${vars[*]} generate")
  echo "submit: generate: job ${id%%;*}"
fi
