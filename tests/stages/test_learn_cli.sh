#!/usr/bin/env bash
# End-to-end checks of bonnet-train-vae and bonnet-sample on a small generated family
# (8 shapes, L = 1, P = 8): --describe at the paper's settings, training, resume reproducing
# the uninterrupted curve, samples -> meshes, and the bad-input behaviour.
# usage: test_learn_cli.sh BIN_DIR MESH_DIR
set -u
BIN=$1
MESHES=$2
. "$(dirname "$0")/lib.sh"
export GLOG_minloglevel=2 PYTHONPATH="$(dirname "$0")"

"$BIN/bonnet-generate-family" -o "$T/raw" --per-class 2 --level 3 --seed 1 2>/dev/null || bad "generate"
# --random-pose moves, turns and scales each shape and changes nothing else: distance ratios
# between vertices are those of the shape without it.
"$BIN/bonnet-generate-family" -o "$T/posed" --per-class 2 --level 3 --seed 1 --random-pose 2>/dev/null &&
  python3 - "$T" <<'PY' && ok || bad "generate --random-pose"
import math, sys
t = sys.argv[1]
def verts(p):
    L = open(p).read().split("\n")
    n = int(L[1].split()[0])
    return [tuple(map(float, l.split())) for l in L[2:2 + n]]
a, b = verts(t + "/raw/folded_001.off"), verts(t + "/posed/folded_001.off")
assert len(a) == len(b) == 642
d = lambda P, i, j: math.dist(P[i], P[j])
s = d(b, 0, 1) / d(a, 0, 1)
assert 0.49 < s < 2.01, s
for i, j in ((0, 300), (5, 641), (100, 200)):
    assert abs(d(b, i, j) / d(a, i, j) - s) < 1e-6 * s, (i, j)
assert max(abs(x - y) for p, q in zip(a, b) for x, y in zip(p, q)) > 1e-3, "not moved"
PY
# The second generator's classes (superellipsoids under Barr's deformations) have the shapes
# their names promise, and each goes through remesh and the conformal map.
"$BIN/bonnet-generate-family" -o "$T/barr" --per-class 1 --level 3 --seed 2 \
  --classes capsule,box,pear,banana,twisted 2>/dev/null && python3 - "$T/barr" <<'PY' && ok || bad "superquadric classes"
import sys
def verts(name):
    L = open("%s/%s_000.off" % (sys.argv[1], name)).read().split("\n")
    return [tuple(map(float, l.split())) for l in L[2:2 + int(L[1].split()[0])]]
ext = lambda P, k: max(p[k] for p in P) - min(p[k] for p in P)
cap, box, pear, ban = verts("capsule"), verts("box"), verts("pear"), verts("banana")
assert 2.0 < ext(cap, 2) / ext(cap, 0) < 3.5, "capsule is not elongated"
r = sorted(sum(x * x for x in p) ** 0.5 for p in box)
assert r[-1] / r[0] > 1.3, "box has no corners"  # a round sphere gives 1
top = [p for p in pear if p[2] > 0.8 * max(q[2] for q in pear)]
bottom = [p for p in pear if p[2] < 0.8 * min(q[2] for q in pear)]
assert ext(top, 0) > 1.3 * ext(bottom, 0), "pear is not tapered"
ends = [p[0] for p in ban if abs(p[2]) > 0.8 * max(abs(q[2]) for q in ban)]
mid = [p[0] for p in ban if abs(p[2]) < 0.1]
assert min(ends) > max(mid) - 0.3 and sum(ends) / len(ends) > sum(mid) / len(mid) + 0.4, "banana is not bent"
PY
for n in capsule box pear banana twisted; do
  "$BIN/bonnet-remesh" "$T/barr/${n}_000.off" -o "$T/barr/$n.ply" --target-vertices 600 --quiet &&
    "$BIN/bonnet-conformal-map" "$T/barr/$n.ply" -o "$T/barr/$n.c.ply" --quiet && ok || bad "map $n"
done
for m in "$T"/raw/*.off; do
  n=$(basename "$m" .off)
  "$BIN/bonnet-remesh" "$m" -o "$T/$n.ply" --target-vertices 600 --quiet &&
    "$BIN/bonnet-conformal-map" "$T/$n.ply" -o "$T/$n.c.ply" --quiet &&
    "$BIN/bonnet-align" "$T/$n.c.ply" --surface "$T/$n.ply" -o "$T/$n.a.ply" --quiet &&
    "$BIN/bonnet-rasterize-to-icosphere" "$T/$n.ply" "$T/$n.a.ply" -o "$T/$n.h5" --level 1 --patch 8 --quiet &&
    "$BIN/bonnet-rasterize-to-icosphere" "$T/$n.ply" "$T/$n.a.ply" -o "$T/$n.xyz.h5" --level 1 --patch 8 --channels coords --quiet ||
    bad "prepare $n"
done
names=$(ls "$T"/raw/*.off | xargs -n1 basename | sed 's/\.off$//')
"$BIN/bonnet-stack" $(for n in $names; do echo "$T/$n.h5"; done) -o "$T/train.h5" --quiet && ok || bad "stack"
"$BIN/bonnet-stack" $(for n in $names; do echo "$T/$n.xyz.h5"; done) -o "$T/train.xyz.h5" --quiet && ok || bad "stack coords"

# --describe at the paper's sphere settings (L = 2, P = 32) and on a 256² disk.
first=$(echo $names | cut -d' ' -f1)
"$BIN/bonnet-rasterize-to-icosphere" "$T/$first.ply" "$T/$first.a.ply" -o "$T/paper.h5" --quiet || bad "raster L2 P32"
"$BIN/bonnet-train-vae" "$T/paper.h5" --describe >"$T/describe.txt" && ok || bad "describe sphere"
for shape in "320 x 32 x 32 x 4" "320 x 16 x 16 x 8" "320 x 8 x 8 x 16" "320 x 4 x 4 x 32" \
  "320 x 2 x 2 x 64" "320 x 1 x 1 x 128" "80 x 512" "80 x 256" "20 x 1024" "20 x 512" \
  "20480" "20 x 2048" "80 x 1024" "320 x 2 x 2 x 64" "320 x 32 x 32 x 2"; do
  grep -q -- "  $shape " "$T/describe.txt" && ok || bad "describe sphere lacks '$shape'"
done
grep -q "FC -> mu  *200 " "$T/describe.txt" && ok || bad "sphere latent is not 200"
# FLOPs by hand: six encoder convs of 2·16·C_in·(320·H·W·C_out) = 83.89 M, merges 2 × 20.97 M,
# heads 2 × 4.10 M; decoder FC 8.19 M, splits 2 × 83.89 M, four sub-pixel convs of 188.74 M,
# the output conv 83.89 M. Training: 3 × forward less the first conv's input gradient.
grep -q "MFLOP per item: forward 1568.28, training step 4620.9[45]" "$T/describe.txt" && ok ||
  bad "sphere FLOPs are not the hand count"
"$BIN/bonnet-remesh" "$MESHES/mushroom.off" -o "$T/disk.ply" --target-vertices 800 --quiet &&
  "$BIN/bonnet-conformal-map" "$T/disk.ply" -o "$T/disk.c.ply" --quiet &&
  "$BIN/bonnet-align" "$T/disk.c.ply" --surface "$T/disk.ply" -o "$T/disk.a.ply" --quiet &&
  "$BIN/bonnet-rasterize-to-icosphere" "$T/disk.ply" "$T/disk.a.ply" -o "$T/disk.h5" --quiet || bad "disk raster"
"$BIN/bonnet-train-vae" "$T/disk.h5" --describe >"$T/describe_disk.txt" && ok || bad "describe disk"
for shape in "128 x 128 x 4" "64 x 64 x 8" "32 x 32 x 16" "16 x 16 x 32" "8192" \
  "32 x 32 x 16" "64 x 64 x 8" "128 x 128 x 4" "256 x 256 x 2"; do
  grep -q -- "  $shape " "$T/describe_disk.txt" && ok || bad "describe disk lacks '$shape'"
done
grep -q "FC -> mu  *100 " "$T/describe_disk.txt" && ok || bad "disk latent is not 100"
# Four encoder convs of 4.19 M, heads 2 × 1.64 M, FC 1.64 M, four sub-pixel convs of 9.44 M.
grep -q "MFLOP per item: forward 59.44, training step 174.1[34]" "$T/describe_disk.txt" && ok ||
  bad "disk FLOPs are not the hand count"

# Training; resume after 2 of 4 epochs reproduces the uninterrupted curve (one thread; a
# constant learning rate, since a cosine schedule spans --epochs and so is refused below).
train_verbose() { "$BIN/bonnet-train-vae" "$T/train.h5" --batch 3 --latent 16 --val-split 0.25 --threads 1 "$@"; }
train() { train_verbose --quiet "$@"; }
train -o "$T/full" --epochs 4 --lr-schedule constant && ok || bad "train"
train -o "$T/part" --epochs 2 --lr-schedule constant &&
  train -o "$T/part" --epochs 4 --lr-schedule constant --resume && ok || bad "train + resume"
train -o "$T/cos" --epochs 2 && ok || bad "train (cosine)"
expect_exit 3 "other options" train -o "$T/cos" --epochs 4 --resume
# Streamed from the file (no memory budget) gives the in-memory run's losses exactly; rotation
# augmentation and the KL options train too.
train -o "$T/stream" --epochs 2 --memory-budget 0 && ok || bad "train streamed"
train -o "$T/aug" --epochs 2 --augment rotate --kl-warmup 1 --free-bits 0.5 --weight-decay 1e-4 &&
  ok || bad "train augmented"
train -o "$T/flips" --epochs 1 --augment flips && ok || bad "train with half-turn augmentation"
# The manifest's summary of the training codes against N(0, I) agrees with latent.h5's
# μ and log σ² (recomputed here), which hold one row per training shape.
[ "$(h5ls "$T/cos/latent.h5" | grep "^logvar " | sed 's/.*Dataset //')" = "{4, 16}" ] &&
  h5ls "$T/cos/latent.h5" | grep -q "^mu  *Dataset {4, 16}" && ok || bad "latent.h5 lacks mu, logvar [4, 16]"
python3 - "$T" <<'PY' && ok || bad "latent_aggregate against latent.h5"
import json, math, re, subprocess, sys
t = sys.argv[1]
def read(name):
    out = subprocess.run(["h5dump", "-d", name, "-y", "-w", "0", t + "/cos/latent.h5"], capture_output=True, text=True).stdout
    v = [float(x) for x in re.findall(r"[-+]?[0-9.]+(?:e[-+]?[0-9]+)?", out[out.index("DATA {") + 6:])]
    return [v[i * 16:(i + 1) * 16] for i in range(4)]
mu, lv = read("/mu"), read("/logvar")
a = json.load(open(t + "/cos/model.pt.manifest.json"))["quality"]["latent_aggregate"]
m2 = sorted(sum(r[j] ** 2 + math.exp(q[j]) for r, q in zip(mu, lv)) / 4 for j in range(16))
assert abs(a["second_moment_max"] - m2[-1]) < 1e-4 * m2[-1] and abs(a["second_moment_min"] - m2[0]) < 1e-4 * m2[0], (a, m2)
spread = 0.5 * sum(x - 1 for x in m2)
narrow = -0.5 * sum(sum(q) for q in lv) / 4
assert abs(a["kl_spread"] - spread) < 1e-3 * (1 + abs(spread)) and abs(a["kl_narrowness"] - narrow) < 1e-3 * (1 + abs(narrow)), (a, spread, narrow)
assert a["active"] == sum(sum(math.exp(q[j]) for q in lv) / 4 < 0.5 for j in range(16)), a
# Four codes span at most three directions: the participation ratio is in [1, 3].
assert 1 <= a["effective_dimensions"] <= 3 + 1e-6 and a["widest_variance"] > 0, a
PY
python3 - "$T" <<'PY' && ok || bad "streamed / augmented / stratified training"
import json, sys
t = sys.argv[1]
q = {r: json.load(open("%s/%s/model.pt.manifest.json" % (t, r)))["quality"] for r in ("cos", "stream", "aug")}
assert q["stream"]["streamed"] and not q["cos"]["streamed"], q
assert q["stream"]["history"] == q["cos"]["history"] or all(
    a[k] == b[k] for a, b in zip(q["stream"]["history"], q["cos"]["history"]) for k in ("train_loss", "val_loss")), "streamed differs"
h = q["aug"]["history"]
assert len(h) == 2 and all(x["train_loss"] == x["train_loss"] for x in h), h
# The split is stratified: one of each class's two shapes held out.
val = q["cos"]["val_names"]
assert sorted(v.rsplit("_", 1)[0] for v in val) == ["elongated", "flattened", "folded", "four-lobed"], val
assert 1 <= q["cos"]["best_val_epoch"] <= 2, q["cos"]
PY
# LibTorch's threads: --threads, else OMP_NUM_THREADS, else the CPUs of the affinity mask
# (docs/design.md#threads); the manifest records the count used.
threads_used() {  # model dir -> quality.threads
  python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["quality"]["threads"])' \
    "$1/model.pt.manifest.json"
}
"$BIN/bonnet-train-vae" "$T/train.h5" --batch 3 --latent 16 --epochs 1 --threads 3 -o "$T/th3" --quiet &&
  [ "$(threads_used "$T/th3")" = 3 ] && ok || bad "--threads 3 is not 3 LibTorch threads"
OMP_NUM_THREADS=2 "$BIN/bonnet-train-vae" "$T/train.h5" --batch 3 --latent 16 --epochs 1 -o "$T/omp2" --quiet &&
  [ "$(threads_used "$T/omp2")" = 2 ] && ok || bad "OMP_NUM_THREADS=2 is not 2 LibTorch threads"
if command -v taskset >/dev/null; then
  env -u OMP_NUM_THREADS taskset -c 0 "$BIN/bonnet-train-vae" "$T/train.h5" --batch 3 --latent 16 \
    --epochs 1 -o "$T/cpu0" --quiet && [ "$(threads_used "$T/cpu0")" = 1 ] && ok ||
    bad "one CPU in the affinity mask is not one LibTorch thread"
fi
# same_curve A B EPOCHS: A/history.csv and B/history.csv have EPOCHS rows, equal in every column
# but the timing.
same_curve() {
  python3 - "$@" <<'PY'
import csv, sys
a, b = (list(csv.DictReader(open(d + "/history.csv"))) for d in sys.argv[1:3])
assert len(a) == len(b) == int(sys.argv[3]), (len(a), len(b))
for x, y in zip(a, b):
    for k in x:
        assert k == "seconds" or x[k] == y[k], (k, x["epoch"], x[k], y[k])
PY
}
same_curve "$T/full" "$T/part" 4 && ok || bad "resumed loss curve differs"
python3 - "$T" <<'PY' && ok || bad "resumed run's manifest and config"
import json, sys
t = sys.argv[1]
m = json.load(open(t + "/part/model.pt.manifest.json"))["quality"]
assert m["resumed_from_epoch"] == 2 and len(m["history"]) == 4, m
assert m["history"][-1]["train_loss"] < m["history"][0]["train_loss"], m["history"]
cfg = json.load(open(t + "/full/config.json"))
assert cfg["domain"] == "sphere" and cfg["level"] == 1 and cfg["patch"] == 8, cfg
assert len(cfg["channel_mean"]) == 2 and all(s > 0 for s in cfg["channel_std"]), cfg
PY
[ -s "$T/full/loss.png" ] && [ -s "$T/full/checkpoint.pt" ] && [ -s "$T/full/latent.h5" ] && ok ||
  bad "loss plot / checkpoint / latent means missing"

# SIGKILL at random moments (mid-epoch, or while a checkpoint is written), three times over one
# run, each time resumed: no model file appears before the end, the checkpoint left is always
# a complete one, and the resumed run ends on the uninterrupted run's curve. Each kill waits for
# the run's own progress line (20-39 epochs past the last kill's), then a random part of two
# epochs: a delay by the clock alone let the three kills run past the end on a faster machine.
RANDOM=31
t0=$(date +%s%N)
train -o "$T/long" --epochs 150 --lr-schedule constant || bad "train 150 epochs"
epoch_ms=$(((($(date +%s%N) - t0) / 1000000 + 149) / 150))
reached=0
for k in 1 2 3; do
  target=$((reached + 20 + RANDOM % 20))
  train_verbose -o "$T/killed" --epochs 150 --lr-schedule constant --resume 2>"$T/killed.log" &
  pid=$!
  until grep -q "epoch $target/150" "$T/killed.log" || ! kill -0 "$pid" 2>/dev/null; do sleep 0.01; done
  delay=$((RANDOM % (2 * epoch_ms + 1)))
  sleep "$(printf '%d.%03d' $((delay / 1000)) $((delay % 1000)))"
  kill -9 "$pid" 2>/dev/null && ok || bad "kill $k: the run had ended before epoch $target"
  wait "$pid" 2>/dev/null
  reached=$target
  [ ! -e "$T/killed/model.pt" ] && ok || bad "kill $k after epoch $target + $delay ms: model.pt written already"
done
train -o "$T/killed" --epochs 150 --lr-schedule constant --resume && ok || bad "resume after the kills"
same_curve "$T/long" "$T/killed" 150 && ok || bad "the killed and resumed run's curve"
python3 -c 'import json, sys; r = json.load(open(sys.argv[1]))["quality"]["resumed_from_epoch"]; assert 0 < r < 150, r' \
  "$T/killed/model.pt.manifest.json" && ok || bad "the last kill was not mid-run"

# Samples of every mode; random ones become meshes (cvt -> dirac -> calibrate).
"$BIN/bonnet-sample" "$T/full" -o "$T/rand" --mode random --count 3 --seed 5 --quiet && ok || bad "random"
"$BIN/bonnet-sample" "$T/full" -o "$T/rand2" --mode random --count 3 --seed 5 --quiet
cmp -s "$T/rand/random_001.h5" "$T/rand2/random_001.h5" && ok || bad "random samples not deterministic"
"$BIN/bonnet-sample" "$T/full" -o "$T/fit" --mode random --count 3 --prior fitted --quiet && ok || bad "fitted prior"
python3 - "$T" <<'PY' && ok || bad "fitted prior codes"
import json, sys
t = sys.argv[1]
s = json.load(open(t + "/fit/samples.json"))["samples"]
assert len(s) == 3 and all(len(x["z"]) == 16 for x in s), s
m = json.load(open(t + "/fit/samples.json.manifest.json"))
assert any(i["path"].endswith("latent.h5") for i in m["inputs"]), m["inputs"]
PY
set -- $names
"$BIN/bonnet-sample" "$T/full" -o "$T/rec" --mode reconstruct --inputs "$T/$1.h5" "$T/$2.h5" --quiet &&
  [ -s "$T/rec/$1.h5" ] && ok || bad "reconstruct"
"$BIN/bonnet-sample" "$T/full" -o "$T/lin" --mode interpolate --inputs "$T/$1.h5" "$T/$2.h5" --steps 4 --quiet &&
  [ -s "$T/lin/interp_003.h5" ] && ok || bad "interpolate linear"
"$BIN/bonnet-sample" "$T/full" -o "$T/tri" --mode interpolate --inputs "$T/$1.h5" "$T/$2.h5" "$T/$3.h5" --steps 3 --quiet &&
  [ "$(ls "$T"/tri/interp_*.h5 | wc -l)" -eq 6 ] && ok || bad "interpolate triangle (6 samples)"
"$BIN/bonnet-sample" "$T/full" -o "$T/enc" --mode encode --inputs "$T/train.h5" --quiet &&
  [ "$(wc -l <"$T/enc/latent.csv")" -eq 9 ] && ok || bad "encode (8 rows + header)"
# Class separation of the codes beside the histogram reference of the same tensors.
"$BIN/bonnet-evaluate-latent" "$T/enc/latent.h5" --stack "$T/train.h5" -o "$T/sep.json" --quiet && ok ||
  bad "evaluate-latent"
python3 - "$T" <<'PY' && ok || bad "evaluate-latent figures"
import json, sys
j = json.load(open(sys.argv[1] + "/sep.json"))
assert j["classes"] == ["elongated", "flattened", "folded", "four-lobed"] and j["counts"]["folded"] == 2, j
for e in j["codes"] + [j["histogram_reference"]]:
    assert e["count"] == 8 and 0 <= e["knn_accuracy"] <= 1 and 0 <= e["probe_accuracy"] <= 1, e
    assert -1 <= e["silhouette"] <= 1, e
assert j["codes"][0]["dimension"] == 16 and j["histogram_reference"]["dimension"] == 32, j
PY
expect_exit 3 "train.h5" "$BIN/bonnet-evaluate-latent" "$T/train.h5"
# A code with a pooled (rotation-invariant) part, scored on that part; generated tensors
# judged against the stack.
train -o "$T/inv" --epochs 1 --invariant 8 && "$BIN/bonnet-train-vae" "$T/train.h5" --describe \
  --latent 16 --invariant 8 | grep -q "Mean, max over faces" && ok || bad "train --invariant"
"$BIN/bonnet-sample" "$T/inv" -o "$T/inv-enc" --mode encode --inputs "$T/train.h5" --quiet &&
  "$BIN/bonnet-stack" "$T"/rand/random_00*.h5 -o "$T/rand.h5" --quiet &&
  "$BIN/bonnet-evaluate-latent" "$T/inv-enc/latent.h5" --dims 8 --stack "$T/train.h5" \
    --samples "$T/rand.h5" -o "$T/inv-sep.json" --quiet && ok || bad "evaluate-latent --dims --samples"
python3 - "$T" <<'PY' && ok || bad "evaluate-latent --dims / --samples figures"
import json, sys
j = json.load(open(sys.argv[1] + "/inv-sep.json"))
assert j["codes"][0]["dimension"] == 8, j["codes"]
g = j["samples"]
assert g["count"] == 3 and abs(sum(g["class_mix"].values()) - 1) < 1e-9, g
assert 0 < g["coverage"] <= 3 / 8 and 0 <= g["one_nna"] <= 1 and g["mmd"] > 0, g
PY
expect_exit 3 "fewer than --dims" "$BIN/bonnet-evaluate-latent" "$T/inv-enc/latent.h5" --dims 17
# The reference predictors of held-out tensors: here the decoder's reconstructions of two
# training shapes, judged by predictors fit on all eight (so PCA 7 reproduces them exactly).
"$BIN/bonnet-stack" "$T/$1.h5" "$T/$2.h5" --names "$1,$2" -o "$T/two.h5" --quiet &&
  "$BIN/bonnet-stack" "$T/rec/$1.h5" "$T/rec/$2.h5" --names "$1,$2" -o "$T/two-rec.h5" --quiet &&
  "$BIN/bonnet-evaluate-latent" --stack "$T/two.h5" --train "$T/train.h5" --pca-dims 2,7 \
    --compare "$T/two-rec.h5,$T/two.h5" -o "$T/pred.json" --quiet && ok || bad "evaluate-latent --train"
python3 - "$T" <<'PY' && ok || bad "evaluate-latent --train figures"
import json, sys
t = sys.argv[1]
p = json.load(open(t + "/pred.json"))["predictors"]
rows = {r["predictor"]: r["mse"] for r in p["rows"]}
assert p["train_count"] == 8 and p["test_count"] == 2, p
assert set(rows) == {"training mean", "class mean", "pca 2 per channel", "pca 7 per channel",
                     t + "/two-rec.h5", t + "/two.h5"}, rows
for c in ("h", "log_density"):
    assert rows[t + "/two.h5"][c] == 0 and rows["pca 7 per channel"][c] < 1e-6, rows
    assert rows[t + "/two-rec.h5"][c] > 0 and rows["training mean"][c] > 0, rows
PY
expect_exit 3 "has no item" "$BIN/bonnet-evaluate-latent" --stack "$T/train.h5" --train "$T/train.h5" \
  --compare "$T/two.h5"
for i in 000 001 002; do
  "$BIN/bonnet-cvt" "$T/rand/random_$i.h5" -o "$T/g$i.cvt.ply" --quiet &&
    "$BIN/bonnet-dirac-reconstruct" "$T/g$i.cvt.ply" -o "$T/g$i.rec.ply" --quiet &&
    "$BIN/bonnet-area-calibrate" "$T/g$i.rec.ply" -o "$T/g$i.ply" --quiet &&
    ok || bad "random_$i to a mesh"
done
python3 - "$T" <<'PY' && ok || bad "generated meshes"
import json, math, sys
from plyutil import read_ply, flipped_domain_faces, signed_volume
t = sys.argv[1]
for i in ("000", "001", "002"):
    V, F = read_ply(t + "/g%s.cvt.ply" % i)
    assert flipped_domain_faces(V, F, True) == 0, i
    V, F = read_ply(t + "/g%s.ply" % i)
    assert all(math.isfinite(c) for v in V for c in v), i
    assert len(V) - 3 * len(F) // 2 + len(F) == 2, "not genus 0"   # Euler characteristic
    assert signed_volume(V, F) > 0, "inside out"
PY

# The coordinate baseline: samples are surfaces straight from cvt.
"$BIN/bonnet-train-vae" "$T/train.xyz.h5" -o "$T/xyz" --epochs 2 --batch 3 --latent 16 --quiet &&
  "$BIN/bonnet-sample" "$T/xyz" -o "$T/xyzs" --count 1 --quiet &&
  "$BIN/bonnet-cvt" "$T/xyzs/random_000.h5" -o "$T/xyz.ply" --quiet &&
  grep -q '"output": "surface (coordinate channels)"' "$T/xyz.ply.manifest.json" && ok || bad "coords baseline"

# Bad input: one line, exit 3, nothing overwritten.
expect_exit 3 "does not match the model" "$BIN/bonnet-sample" "$T/full" -o "$T/bad1" --mode reconstruct --inputs "$T/paper.h5"
expect_exit 3 "does not match the model" "$BIN/bonnet-sample" "$T/full" -o "$T/bad2" --mode encode --inputs "$T/train.xyz.h5"
: >"$T/empty.h5"
expect_exit 3 "empty.h5" "$BIN/bonnet-train-vae" "$T/empty.h5" -o "$T/bad3"
expect_exit 3 "fewer than 2" "$BIN/bonnet-train-vae" "$T/$1.h5" -o "$T/bad4"
before=$(sha256sum <"$T/part/model.pt")
head -c 2000 "$T/part/checkpoint.pt" >"$T/trunc" && mv "$T/trunc" "$T/part/checkpoint.pt"
expect_exit 3 "corrupt or truncated checkpoint" train -o "$T/part" --epochs 6 --lr-schedule constant --resume
[ "$before" = "$(sha256sum <"$T/part/model.pt")" ] && [ ! -e "$T/part/model.pt.tmp."* ] && ok || bad "model overwritten"
expect_exit 3 "another dataset" "$BIN/bonnet-train-vae" "$T/train.h5" -o "$T/full" --epochs 6 --resume --batch 4 --latent 16 --val-split 0.25 --lr-schedule constant
cp "$T/full/model.pt" "$T/model.bak"; head -c 100 "$T/model.bak" >"$T/full/model.pt"
expect_exit 3 "cannot load the weights" "$BIN/bonnet-sample" "$T/full" -o "$T/bad5"
[ ! -e "$T/bad5/samples.json" ] && ok || bad "output written on error"
# A config whose grid would build a network of billions of weights is refused before it is built.
cp -r "$T/full" "$T/huge" && cp "$T/model.bak" "$T/huge/model.pt" &&
  python3 -c 'import json,sys; c=json.load(open(sys.argv[1])); c["level"]=12; json.dump(c,open(sys.argv[2],"w"))' \
    "$T/full/config.json" "$T/huge/config.json"
expect_exit 3 "level outside" "$BIN/bonnet-sample" "$T/huge" -o "$T/bad6"
report
