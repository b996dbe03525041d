#!/usr/bin/env bash
# The CI-sized held-out check of the generative model (docs/results.md, "Held-out learning"):
# a small family of five generated classes under random poses goes through the pipeline to
# tensors (L = 1, P = 8), a quarter of each class is held out before training, and two
# curvature VAEs must separate the held-out shapes' classes by leave-one-out 5-NN: one with a
# pooled latent part (--invariant, --augment rotate) on that part, and the paper's encoder on
# maps whose rotation is fixed by their Willmore moment frame (align --rotation willmore) on
# its whole code. Accuracy >= 0.80 each (the issue's bound for this size). The histogram
# reference must reach it too (the data can show it).
# usage: test_learn_heldout.sh BIN_DIR
set -u
BIN=$1
. "$(dirname "$0")/lib.sh"
export GLOG_minloglevel=2 OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}

"$BIN/bonnet-generate-family" -o "$T/raw" --per-class 16 --level 3 --seed "${HELDOUT_SEED:-3}" --random-pose \
  --classes elongated,flattened,four-lobed,folded,sulcal 2>/dev/null || bad "generate"
prepare() {
  local n=$1
  "$BIN/bonnet-remesh" "$T/raw/$n.off" -o "$T/$n.ply" --target-vertices 600 --quiet &&
    "$BIN/bonnet-conformal-map" "$T/$n.ply" -o "$T/$n.c.ply" --quiet &&
    "$BIN/bonnet-align" "$T/$n.c.ply" --surface "$T/$n.ply" -o "$T/$n.a.ply" --quiet &&
    "$BIN/bonnet-rasterize-to-icosphere" "$T/$n.ply" "$T/$n.a.ply" -o "$T/$n.h5" --level 1 --patch 8 --quiet &&
    "$BIN/bonnet-align" "$T/$n.c.ply" --surface "$T/$n.ply" -o "$T/$n.w.ply" --rotation willmore --quiet &&
    "$BIN/bonnet-rasterize-to-icosphere" "$T/$n.ply" "$T/$n.w.ply" -o "$T/w/$n.h5" --level 1 --patch 8 --quiet
}
export -f prepare
export BIN T
mkdir -p "$T/w"
names=$(ls "$T"/raw/*.off | xargs -n1 basename | sed 's/\.off$//')
echo "$names" | xargs -P 2 -n 1 bash -c 'prepare "$1" || echo "$1" >>"$T/failed"' _
[ ! -e "$T/failed" ] && ok || bad "prepare: $(cat "$T/failed")"
test_names=$(echo "$names" | grep -E '_0(03|07|11|15)$')
train_names=$(echo "$names" | grep -vE '_0(03|07|11|15)$')
for w in "" w; do  # the canonical tensors, and in w/ those of the Willmore frame
  "$BIN/bonnet-stack" $(for n in $train_names; do echo "$T/${w:+w/}$n.h5"; done) -o "$T/train$w.h5" --quiet &&
    "$BIN/bonnet-stack" $(for n in $test_names; do echo "$T/${w:+w/}$n.h5"; done) -o "$T/test$w.h5" --quiet &&
    ok || bad "stack $w"
done
"$BIN/bonnet-train-vae" "$T/train.h5" -o "$T/model" --epochs 40 --batch 8 --latent 40 --invariant 32 \
  --augment rotate --threads 1 --quiet && ok || bad "train"
"$BIN/bonnet-sample" "$T/model" -o "$T/enc" --mode encode --inputs "$T/test.h5" --quiet &&
  "$BIN/bonnet-evaluate-latent" "$T/enc/latent.h5" --dims 32 --stack "$T/test.h5" -o "$T/sep.json" \
    --quiet && ok || bad "encode + evaluate-latent"
"$BIN/bonnet-train-vae" "$T/trainw.h5" -o "$T/model.w" --epochs 40 --batch 8 --latent 40 \
  --kl-weight 100 --kl-warmup 10 --threads 1 --quiet && ok || bad "train (Willmore frame)"
"$BIN/bonnet-sample" "$T/model.w" -o "$T/enc.w" --mode encode --inputs "$T/testw.h5" --quiet &&
  "$BIN/bonnet-evaluate-latent" "$T/enc.w/latent.h5" --stack "$T/testw.h5" -o "$T/sep.w.json" \
    --quiet && ok || bad "encode + evaluate-latent (Willmore frame)"
python3 - "$T/sep.json" "$T/sep.w.json" <<'PY' && ok || bad "held-out separation"
import json, sys
for what, path in (("pooled code", sys.argv[1]), ("Willmore frame, paper's encoder", sys.argv[2])):
    j = json.load(open(path))
    code, ref = j["codes"][0], j["histogram_reference"]
    print("held-out 5-NN: %s %.3f (silhouette %.3f), histogram %.3f" %
          (what, code["knn_accuracy"], code["silhouette"], ref["knn_accuracy"]))
    assert code["count"] == 20 and len(j["classes"]) == 5, j
    assert ref["knn_accuracy"] >= 0.8, ref
    assert code["knn_accuracy"] >= 0.8, (what, code)
PY
report
