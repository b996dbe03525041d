#!/usr/bin/env bash
# Pictures of a bench_learning.py model (run it with --rebuild N first): a sheet of rebuilt
# N(0, I) samples and one of fitted-prior samples, each captioned with its prior and its
# nearest held-out shape in CD-L1; the first PAIRS N(0, I) samples above their nearest
# training shape (bonnet-evaluate --nearest-only over the whole training set); the held-out
# codes' scatter.
# usage: bench/learning_pictures.sh BIN_DIR WORK VARIANT OUT_DIR [COUNT=8] [PAIRS=4]
set -euo pipefail
BIN=$1 WORK=$2 V=$3 OUT=$4 N=${5:-8} PAIRS=${6:-4}
R=$WORK/runs
mkdir -p "$OUT"
caption() {  # caption FIGURES.json LABEL COUNT: "LABEL i: nearest NAME" per sample
  python3 - "$@" <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))["samples"]
print(",".join("%s %d: nearest %s" % (sys.argv[2], i, n["reference"])
               for i, n in enumerate(g["nearest"][:int(sys.argv[3])])))
PY
}
for prior in standard fitted; do
  label=$([ $prior = standard ] && echo 'N(0\, I)' || echo "fitted prior")  # '\,': no separator
  mapfile -t meshes < <(ls "$R/rebuilt/$V-$prior"/random_[0-9][0-9][0-9].ply | head -n "$N")
  "$BIN/bonnet-render" "${meshes[@]}" --captions "$(caption "$R/$V-$prior-chamfer.json" "$label" \
    "${#meshes[@]}")" --columns 4 --size 260x260 -o "$OUT/$V-$prior-samples.png" --quiet
done
# The training shapes: bench_learning's split (every --test-every-th of a class is held out).
mapfile -t train < <(python3 - "$WORK" <<'PY'
import json, os, sys
w = sys.argv[1]
every = json.load(open(os.path.join(w, "summary.json")))["args"]["test_every"]
for f in sorted(os.listdir(os.path.join(w, "meshes"))):
    n = os.path.splitext(f)[0]
    if int(n.rsplit("_", 1)[1]) % every != every - 1:
        print(os.path.join(w, "pipeline", "remesh", n + ".ply"))
PY
)
mapfile -t samples < <(ls "$R/rebuilt/$V-standard"/random_[0-9][0-9][0-9].ply | head -n "$PAIRS")
near=$OUT/$V-standard-nearest-training.json
"$BIN/bonnet-evaluate" --generated "${samples[@]}" --references "${train[@]}" --nearest-only \
  -o "$near" --quiet
mapfile -t pairs < <(python3 - "$near" "$WORK" <<'PY'
import json, os, sys
for n in json.load(open(sys.argv[1]))["samples"]["nearest"]:
    print(os.path.join(sys.argv[2], "pipeline", "remesh", n["reference"] + ".ply"))
PY
)
captions=$(python3 - "$near" <<'PY'
import json, sys
near = json.load(open(sys.argv[1]))["samples"]["nearest"]
print(",".join(["N(0\\, I) %d" % i for i in range(len(near))] +
               ["nearest training: %s (CD %.3f)" % (n["reference"], n["distance"]) for n in near]))
PY
)
"$BIN/bonnet-render" "${samples[@]}" "${pairs[@]}" --captions "$captions" --columns "$PAIRS" \
  --size 260x260 -o "$OUT/$V-standard-nearest-training.png" --quiet
"$BIN/bonnet-render" --latent "$R/$V-test-encode/latent.h5" --captions "held-out codes of $V" \
  -o "$OUT/$V-heldout-codes.png" --quiet
echo "learning_pictures: $OUT/$V-{standard,fitted}-samples.png, $V-standard-nearest-training.png, $V-heldout-codes.png"
