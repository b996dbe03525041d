#!/usr/bin/env bash
# One Slurm array task: builds one shape's output of one stage through Makefile.pipeline, so
# make's content stamps decide what (if anything) runs. Submitted by submit.sh.
# usage: task.sh REPO LIST OFFSET TARGET_PATTERN [make variables...]
#   LIST: file with one shape per line; the task's shape is line OFFSET + SLURM_ARRAY_TASK_ID
#   TARGET_PATTERN: output path with % for the shape, e.g. work/cvt/%.ply
set -euo pipefail
repo=$1 list=$2 offset=$3 pattern=$4
shift 4
index=$((offset + ${SLURM_ARRAY_TASK_ID:-0}))
shape=$(sed -n "$((index + 1))p" "$list")
[ -n "$shape" ] || { echo "task.sh: no shape at index $index of $list" >&2; exit 2; }
cd "$repo"
echo "task.sh: ${pattern//%/$shape} (job ${SLURM_JOB_ID:-local}, task ${SLURM_ARRAY_TASK_ID:-0})" >&2
exec make -f Makefile.pipeline "$@" "${pattern//%/$shape}"
