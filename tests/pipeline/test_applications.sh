#!/usr/bin/env bash
# The paper's applications as make targets at small sizes (600 vertices, L = 1, P = 8, a few
# epochs): interpolation in representation space between the landmark-aligned cow and bull;
# transformed copies of blobby (curvature VAE against the coordinate VAE);
# on a generated family (3 classes x 3) random generation, latent interpolation (a triangle
# of 10 meshes), latent clustering (both models, silhouettes); and the report as HTML,
# opened in headless Chromium: every picture loads, the screenshot shows the page, and a
# broken picture is caught.
# usage: test_applications.sh REPO_ROOT BIN_DIR MESH_DIR
set -u
ROOT=$1 BIN=$2 MESHES=$3
. "$(dirname "$0")/../stages/lib.sh"
export GLOG_minloglevel=2 PYTHONPATH="$(dirname "$0"):$(dirname "$0")/../stages"
mkdir -p "$T/params"
cp "$ROOT"/pipelines/params/*.json "$T/params/"
echo "--per-class 3 --level 3 --seed 1 --classes elongated,flattened,four-lobed" >"$T/family.args"
python3 - "$T/params" <<'PY'
import json, sys
d = sys.argv[1]
def edit(stage, **kw):
    j = json.load(open(f"{d}/{stage}.json")); j.update(kw); json.dump(j, open(f"{d}/{stage}.json", "w"))
edit("remesh", target_vertices=600)
edit("rasterize-to-icosphere", level=1, patch=8)
edit("train-vae", epochs=4, latent=16, batch=3)
edit("sample", count=3)
PY

# Interpolation in representation space: the landmarks land (1e-12), 5 blends at t = k/4
# become valid genus-0 meshes, the sheet holds both inputs and the blends.
# At 1000 vertices: at 600 the Möbius map that spreads the cow's landmarks folds the
# map beyond repair (docs/notes.md).
mkdir -p "$T/animals" "$T/aparams"
cp "$MESHES/cow.off" "$MESHES/bull.off" "$T/animals/"
cp "$T"/params/*.json "$T/aparams/"
echo '{"target_vertices": 1000}' >"$T/aparams/remesh.json"
out=$(make -s -C "$ROOT" -f Makefile.pipeline DATASET="$T/animals" WORK="$T/awork" PARAMS="$T/aparams" \
  BIN="$BIN" -j2 interpolation 2>&1) || bad "make interpolation failed: $(echo "$out" | tail -5)"
python3 - "$T/awork" <<'PY' && ok || bad "interpolation"
import json, sys
from plyutil import read_ply, signed_volume
w = sys.argv[1]
for s in ("cow", "bull"):
    q = json.load(open(w + "/align-landmarks/%s.ply.manifest.json" % s))["quality"]
    assert q["mode"] == "landmarks" and q["landmark_error"] < 1e-12 and q["flipped_after"] == 0, q
b = json.load(open(w + "/interpolate/blend-cow-bull/blends.json"))["blends"]
assert [x["t"] for x in b] == [0, 0.25, 0.5, 0.75, 1], b
n = [x["vertex_count"] for x in b]
assert all(abs(n[k] - (n[0] + k * (n[4] - n[0]) / 4)) <= 1 for k in range(5)), n
for x in b:
    V, F = read_ply(w + "/area-calibrate/samples-blend-cow-bull/%s.ply" % x["id"])
    assert len(V) - 3 * len(F) // 2 + len(F) == 2 and signed_volume(V, F) > 0, x["id"]
q = json.load(open(w + "/render/interpolation.png.manifest.json"))["quality"]
assert q["meshes"] == 7 and q["width"] == 7 * 400, q
PY

# Transformed copies: 8 copies of blobby, 2 held out, both models; the summary and the sheet.
mkdir -p "$T/blobby" "$T/no-overlay"
cp "$MESHES/blobby.off" "$T/blobby/"
out=$(make -s -C "$ROOT" -f Makefile.pipeline DATASET="$T/blobby" WORK="$T/twork" PARAMS="$T/params" \
  BIN="$BIN" TRANSFORM_COUNT=8 TRANSFORM_VAL=2 TRANSFORM_PARAMS="$T/no-overlay" -j2 transformed 2>&1) ||
  bad "make transformed failed: $(echo "$out" | tail -5)"
python3 - "$T/twork/transformed" <<'PY' && ok || bad "transformed copies"
import json, math, sys
w = sys.argv[1]
t = json.load(open(w + "/copies/transforms.json"))["copies"]
assert len(t) == 8 and len({round(c["scale"], 9) for c in t.values()}) == 8, t
for c in t.values():
    R = c["rotation"]
    assert all(abs(sum(R[i][k] * R[j][k] for k in range(3)) - (i == j)) < 1e-12 for i in range(3) for j in range(3))
    assert 0.5 <= c["scale"] <= 2, c
for n in ("copy_0001", "copy_0007"):
    q = json.load(open(w + "/align/%s.ply.manifest.json" % n))["quality"]
    assert q["registration"]["reference"].endswith("align/copy_0000.ply"), q
s = json.load(open(w + "/transformed-summary.json"))
assert s["held_out"] == 2 and set(s["models"]) == {"curvature", "coords"}, s
for m in s["models"].values():
    assert m["trained_on"] == 6 and 0 < m["chamfer_l1_mean"] < 1 and math.isfinite(m["hausdorff_mean"]), m
q = json.load(open(w + "/render/transformed.png.manifest.json"))["quality"]
assert q["meshes"] == 6 and q["width"] == 2 * 400 and q["height"] == 3 * 400, q
PY

run() {
  make -s -C "$ROOT" -f Makefile.pipeline DATASET=generated FAMILY_ARGS_FILE="$T/family.args" \
    WORK="$T/work" PARAMS="$T/params" BIN="$BIN" -j2 "$@" 2>&1
}
out=$(run generate latent-interpolation clustering report REPORT_ALSO="$T/awork $T/twork") ||
  bad "make failed: $(echo "$out" | tail -5)"
W=$T/work

# Latent interpolation: 10 mixes (4 per edge) as valid genus-0 meshes on a triangle sheet.
python3 - "$W" <<'PY' && ok || bad "latent interpolation"
import glob, json, sys
from plyutil import read_ply, signed_volume
from pngutil import read_png
w = sys.argv[1]
s = json.load(open(w + "/sample/curvature-interp/samples.json"))["samples"]
assert len(s) == 10, len(s)
for x in s:
    assert abs(sum(x["mix"]) - 1) < 1e-9 and min(x["mix"]) >= 0, x["mix"]
    V, F = read_ply(w + "/area-calibrate/samples-curvature-interp/%s.ply" % x["id"])
    assert len(V) - 3 * len(F) // 2 + len(F) == 2 and signed_volume(V, F) > 0, x["id"]
m = json.load(open(w + "/render/latent-interpolation.png.manifest.json"))["quality"]
assert m["meshes"] == 10 and m["width"] == 4 * 400 and m["height"] == 4 * 400, m
# The triangle: row 3 (the apex) holds one picture in the middle, its corners stay white.
W_, H_, rows = read_png(w + "/render/latent-interpolation.png")
assert all(p == (255, 255, 255) for p in rows[1300][:500]), "apex row not indented"
assert any(p != (255, 255, 255) for p in rows[1300][600:1000]), "apex missing"
PY

# Latent clustering: both models, three classes, silhouettes in [-1, 1], a picture per model.
python3 - "$W" <<'PY' && ok || bad "latent clustering"
import json, sys
from pngutil import read_png
from colorsys import rgb_to_hsv
w = sys.argv[1]
q = json.load(open(w + "/render/latent-clusters.png.manifest.json"))["quality"]
assert q["classes"] == ["elongated", "flattened", "four-lobed"], q["classes"]
assert [p["title"] for p in q["panels"]] == ["curvature VAE", "coordinate VAE"], q["panels"]
for p in q["panels"]:
    assert p["points"] == 9 and -1 <= p["silhouette"] <= 1 and -1 <= p["silhouette_plane"] <= 1, p
width, height, rows = read_png(w + "/render/latent-clusters.png")
assert width == 2 * 640 and height == 520, (width, height)
# One colour per class (Tableau blue, orange, green), each on both panels.
for rgb in ((31, 119, 180), (255, 127, 14), (44, 160, 44)):
    for x0 in (0, 640):
        assert any(row[x] == rgb for row in rows for x in range(x0, x0 + 640)), (rgb, x0)
PY

# The report: Markdown and HTML with the application sections.
R=$W/report
grep -q "latent clustering" "$R/index.md" && grep -q "latent-interpolation.png" "$R/index.md" &&
  grep -q "samples-curvature.png" "$R/index.md" && grep -q "awork/render/interpolation.png" "$R/index.md" &&
  grep -q "^| coords | 6 |" "$R/index.md" &&
  grep -q "<table>" "$R/index.html" && ok ||
  bad "report sections"

# A real browser: every picture loads, the screenshot shows the page.
BROWSER=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$BROWSER" ]; then
  bad "chromium not installed (scripts/install-deps.sh installs it)"
else
  browse() { "$BROWSER" --headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$T/chromium" "$@" 2>/dev/null; }
  n_img=$(grep -o "<img " "$R/index.html" | wc -l)
  browse --virtual-time-budget=10000 --dump-dom "file://$R/index.html" >"$T/dom.html"
  grep -q "<body data-images=\"$n_img\" data-broken=\"\">" "$T/dom.html" && [ "$n_img" -ge 20 ] && ok ||
    bad "pictures did not all load ($n_img in the page): $(grep -o '<body[^>]*>' "$T/dom.html")"
  (cd "$T" && browse --window-size=1280,1600 --screenshot="$T/report.png" "file://$R/index.html")
  python3 - "$T/report.png" <<'PY' && ok || bad "screenshot"
import sys
from pngutil import read_png
w, h, rows = read_png(sys.argv[1])
ink = sum(1 for r in rows[::4] for p in r[::4] if p != (255, 255, 255)) / (len(rows[::4]) * len(rows[0][::4]))
assert w == 1280 and h == 1600 and ink > 0.03, (w, h, ink)
PY
  # The check itself: a picture that is gone is reported by name.
  mv "$W/render/latent-clusters.png" "$T/moved.png"
  browse --virtual-time-budget=10000 --dump-dom "file://$R/index.html" >"$T/dom2.html"
  grep -q 'data-broken="[^"]*latent-clusters.png"' "$T/dom2.html" && ok || bad "a missing picture went unnoticed"
  mv "$T/moved.png" "$W/render/latent-clusters.png"
fi

# `make clean` removes what every rule above wrote, the stamps, locks and logs: only the
# generated family's dataset folder (raw) is left.
clean() { make -s -C "$ROOT" -f Makefile.pipeline PARAMS="$T/params" BIN="$BIN" "$@" clean >/dev/null; }
clean DATASET="$T/animals" WORK="$T/awork" && clean DATASET="$T/blobby" WORK="$T/twork" &&
  clean DATASET=generated FAMILY_ARGS_FILE="$T/family.args" WORK="$W" || bad "make clean failed"
left=$(cd "$T" && find awork twork work -mindepth 1 -maxdepth 1 ! -path work/raw | sort | tr '\n' ' ')
[ -z "$left" ] && ok || bad "make clean left $left"
report
