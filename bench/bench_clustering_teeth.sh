#!/usr/bin/env bash
# Latent clustering on the paper's disk data: the two tooth collections of
# ../shared/data/teeth (pnas, hdm: different primates), encoded by the curvature VAE and the
# coordinate VAE (make clustering, TRAIN_DOMAIN=disk, a class map by collection); prints
# each model's silhouette scores and leaves the scatter plot in WORK/work/render. Every
# tooth's free disk rotation is registered to REFERENCE's (default B03; "none": not at all).
# usage: bench/bench_clustering_teeth.sh BIN_DIR [WORK_DIR] [EPOCHS] [REFERENCE]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=$(cd "$1" && pwd)
W=${2:-$ROOT/work/bench-clustering-teeth}
EPOCHS=${3:-60}
REFERENCE=${4:-B03}
TEETH=${BONNET_TEETH_DIR:-$ROOT/../shared/data/teeth}
[ -d "$TEETH/pnas" ] && [ -d "$TEETH/hdm" ] || { echo "bench_clustering_teeth: no teeth in $TEETH"; exit 77; }
mkdir -p "$W/raw" "$W/params"
python3 - "$TEETH" "$W" <<'PY'
import json, os, sys
teeth, w = sys.argv[1:]
classes = {}
for c in ("pnas", "hdm"):
    for f in sorted(os.listdir(os.path.join(teeth, c))):
        if f.endswith(".off"):
            name = f[:-4]
            assert name not in classes, "duplicate tooth name " + name
            classes[name] = c
            dst = os.path.join(w, "raw", f)
            if not os.path.islink(dst):
                os.symlink(os.path.join(teeth, c, f), dst)
json.dump(classes, open(os.path.join(w, "classes.json"), "w"), indent=1, sort_keys=True)
print("bench_clustering_teeth: %d teeth (%d pnas, %d hdm)" % (len(classes),
      sum(v == "pnas" for v in classes.values()), sum(v == "hdm" for v in classes.values())))
PY
cp "$ROOT"/pipelines/params/*.json "$W/params/"
python3 - "$W/params/train-vae.json" "$EPOCHS" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); j.update(epochs=int(sys.argv[2]), batch=16)
json.dump(j, open(sys.argv[1], "w"), indent=2)
PY
t0=$(date +%s)
make -s -C "$ROOT" -f Makefile.pipeline -j"$(nproc)" BIN="$BIN" DATASET="$W/raw" WORK="$W/work" \
  PARAMS="$W/params" TRAIN_DOMAIN=disk CLASSES="$W/classes.json" \
  $([ "$REFERENCE" = none ] || echo "ALIGN_REFERENCE=$REFERENCE") clustering
python3 - "$W/work/render/latent-clusters.png.manifest.json" "$(( $(date +%s) - t0 ))" <<'PY'
import json, sys
q = json.load(open(sys.argv[1]))["quality"]
print("classes:", ", ".join(q["classes"]), "| wall time %s s" % sys.argv[2])
print("| model | teeth | silhouette (latent) | silhouette (PC plane) | PC1 + PC2 variance (%) |")
print("|---|---|---|---|---|")
for p in q["panels"]:
    print("| %s | %d | %.3f | %.3f | %.0f |" % (p["title"], p["points"], p["silhouette"],
          p["silhouette_plane"], 100 * sum(p["pc_variance"])))
PY
echo "picture: $W/work/render/latent-clusters.png"
