#!/usr/bin/env bash
# Determinism: every stage run twice over the same inputs, once with --threads 1 and
# OPENBLAS_NUM_THREADS=1 and once with 2 and 2, writes byte-identical outputs, and manifests
# equal but for their timing fields; so does a conformal map large enough for OpenBLAS to
# split its work between threads.
# The learning stages (train-vae, sample) are byte-identical run to run at one thread count;
# across thread counts LibTorch's threaded reductions change the last bits, and Adam, which
# divides each gradient by its own magnitude, turns a changed sign of a near-zero gradient into
# a full step, so there only the losses are held (to 1e-5 relative; docs/design.md#threads).
# usage: test_determinism.sh BIN_DIR MESH_DIR
set -u
BIN=$1 MESHES=$2
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/stage_commands.sh"
export GLOG_minloglevel=2

run_all() {
  for s in $ORDER; do
    stage_built "$s" || continue
    exe=$BIN/bonnet-$s
    # shellcheck disable=SC2086
    OPENBLAS_NUM_THREADS=$1 $exe ${CMD[$s]} --threads "$1" --quiet ||
      bad "$s: run with --threads $1 failed"
  done
}
run_all 1
mkdir "$T/first"
find "$T" -mindepth 1 -maxdepth 1 ! -name first ! -name err -exec mv {} "$T/first/" \;
run_all 2
LEARN="m g"
python3 - "$T" "$LEARN" <<'PY' && ok || bad "outputs differ between the two runs"
import json, os, sys
t, learn = sys.argv[1], sys.argv[2].split()
def timing(k):
    return k in ("seconds", "peak_rss_mib") or k.endswith("_seconds") or k.endswith("_s")
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if not timing(k)}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
diffs = []
for root, _, files in os.walk(os.path.join(t, "first")):
    if os.path.relpath(root, os.path.join(t, "first")).split(os.sep)[0] in learn:
        continue  # compared below
    for f in files:
        a = os.path.join(root, f)
        b = os.path.join(t, os.path.relpath(a, os.path.join(t, "first")))
        if not os.path.exists(b):
            diffs.append(b + " missing")
        elif f.endswith(".json"):
            ja, jb = json.load(open(a)), json.load(open(b))
            if f.endswith("manifest.json"):
                ja.pop("command_line", None), jb.pop("command_line", None)
            if strip(ja) != strip(jb):
                diffs.append(os.path.relpath(b, t))
        elif open(a, "rb").read() != open(b, "rb").read():
            diffs.append(os.path.relpath(b, t))
if diffs:
    print("differ:", " ".join(sorted(diffs)))
    sys.exit(1)
PY
# The learning stages: byte-identical again at two threads; the losses as at one thread.
if [ -x "$BIN/bonnet-train-vae" ]; then
  for d in $LEARN; do mv "$T/$d" "$T/$d.2"; done
  # shellcheck disable=SC2086
  OPENBLAS_NUM_THREADS=2 "$BIN/bonnet-train-vae" ${CMD[train-vae]} --threads 2 --quiet &&
    OPENBLAS_NUM_THREADS=2 "$BIN/bonnet-sample" ${CMD[sample]} --threads 2 --quiet ||
    bad "learning stages, second run"
  # (checkpoint.pt is left out: it carries the epochs' timings.)
  for f in m/model.pt m/latent.h5 g/random_000.h5 g/random_001.h5; do
    cmp -s "$T/$f" "$T/${f/\//.2/}" && ok || bad "$f differs between two runs at --threads 2"
  done
  python3 - "$T/first/m/history.csv" "$T/m/history.csv" <<'PY' && ok || bad "losses differ between thread counts"
import csv, sys
a, b = (list(csv.DictReader(open(p))) for p in sys.argv[1:])
assert len(a) == len(b)
for ra, rb in zip(a, b):
    for k in ra:
        if k != "seconds":
            x, y = float(ra[k]), float(rb[k])
            assert abs(x - y) <= 1e-5 * max(abs(x), abs(y), 1e-12), (k, x, y)
PY
fi
# At 400 vertices OpenBLAS works on one thread anyway; at 2000 a threaded BLAS changed the
# conformal map's last bits until the geometry stages ran it on one thread.
"$BIN/bonnet-remesh" "$MESHES/bunny00.off" -o "$T/big.ply" --target-vertices 2000 --quiet &&
  for n in 1 2; do
    OPENBLAS_NUM_THREADS=$n "$BIN/bonnet-conformal-map" "$T/big.ply" -o "$T/big.$n.ply" --quiet
  done && cmp -s "$T/big.1.ply" "$T/big.2.ply" && ok ||
  bad "a 2000-vertex conformal map differs between OPENBLAS_NUM_THREADS=1 and 2"
report
