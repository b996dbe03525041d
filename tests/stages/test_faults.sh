#!/usr/bin/env bash
# Disk full: every stage, rerun over its own complete output where writing fails (a file size
# limit with SIGXFSZ ignored, so writes fail with EFBIG, as on a full disk), exits 1 with one
# line, leaves no temporary behind, and leaves the older output and its manifest byte for byte
# as they were. Killed: every stage, SIGKILLed at random moments of a rerun, leaves no manifest
# that disagrees with the files it lists (only temporaries, which the DAG removes), and a rerun
# then completes. Corrupt HDF5 files that crash libhdf5 itself (tests/fuzz/upstream/hdf5):
# exit 3 and one line naming the file, not a bare segmentation fault.
# usage: test_faults.sh BIN_DIR MESH_DIR
set -u
BIN=$1 MESHES=$2
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/stage_commands.sh"
export GLOG_minloglevel=2

RANDOM=34  # the kill moments, the same every run
# Every file of a stage's output (a file and its manifest, or a directory), with its hash.
digest() {
  if [ -d "$1" ]; then find "$1" -type f; else ls "$1" "$1.manifest.json"; fi 2>/dev/null |
    sort | xargs -r sha256sum
}

for s in $ORDER; do
  stage_built "$s" || continue
  exe=$BIN/bonnet-$s
  t0=$(date +%s%N)
  # shellcheck disable=SC2086
  $exe ${CMD[$s]} --quiet || { bad "$s: run failed"; continue; }
  ms=$((($(date +%s%N) - t0) / 1000000))
  out=$(echo ${CMD[$s]} | sed -E 's/.*-o ([^ ]+).*/\1/')
  before=$(digest "$out")
  # Limits (KiB) at 1/2 and 15/16 of the largest file the stage writes: the write fails midway,
  # or (HDF5 caches its writes) only when the file is closed.
  largest=$(find "$out" -type f -printf '%s\n' | sort -n | tail -1)
  for limit in $((largest / 2048)) $((largest * 15 / 16384)); do
    # shellcheck disable=SC2086
    err=$( (trap '' XFSZ; ulimit -f "$limit"; exec $exe ${CMD[$s]} --quiet) 2>&1 >/dev/null)
    rc=$?
    [ -n "${VERBOSE:-}" ] && echo "$s, $limit KiB: $err"
    what="$s: disk full at $limit KiB"
    if [ "$rc" -ne 1 ]; then bad "$what: exit $rc, expected 1 ($err)"; continue; fi
    [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] && ok || bad "$what: not one line: $err"
    echo "$err" | grep -qE "cannot (write|create)" && ok || bad "$what: message: $err"
    [ "$(digest "$out")" = "$before" ] && ok || bad "$what: the older output changed"
    left=$(find "$T" -name '*.tmp.*')
    [ -z "$left" ] && ok || { bad "$what: temporaries left: $left"; rm -f $left; }
  done
  # SIGKILL at three moments within 1.2 times the run's own duration.
  for _ in 1 2 3; do
    delay=$((RANDOM % (ms * 12 / 10 + 1)))
    # shellcheck disable=SC2086
    $exe ${CMD[$s]} --quiet 2>/dev/null &
    pid=$!
    sleep "$(printf '%d.%03d' $((delay / 1000)) $((delay % 1000)))"
    kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    manifests_agree "$out" && ok || bad "$s: killed after $delay ms: a manifest disagrees with its files"
    find "$T" -name '*.tmp.*' -delete
  done
  # shellcheck disable=SC2086
  $exe ${CMD[$s]} --quiet && manifests_agree "$out" && ok || bad "$s: the rerun after the kills"
done

upstream=$(dirname "$0")/../fuzz/upstream/hdf5
for f in "$upstream"/segv-*.h5 "$upstream"/memcpy-*.h5; do
  expect_exit 3 "error: $f: " "$BIN/bonnet-cvt" "$f" -o "$T/crash.ply"
  expect_exit 3 "error: $f: " "$BIN/bonnet-evaluate-latent" --stack "$f" -o "$T/crash.json"
done
report
