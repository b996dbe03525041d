#!/usr/bin/env bash
# End-to-end checks of bonnet-cvt, bonnet-dirac-reconstruct, bonnet-area-calibrate and
# bonnet-evaluate on a real mesh (hand, 1500 vertices), plus their bad-input behaviour.
# usage: test_recon_cli.sh BIN_DIR MESH_DIR
set -u
BIN=$1
MESHES=$2
. "$(dirname "$0")/lib.sh"
"$BIN/bonnet-remesh" "$MESHES/hand.off" -o "$T/hand.ply" --target-vertices 1500 --quiet &&
  "$BIN/bonnet-conformal-map" "$T/hand.ply" -o "$T/hand.c.ply" --quiet &&
  "$BIN/bonnet-align" "$T/hand.c.ply" --surface "$T/hand.ply" -o "$T/hand.a.ply" --quiet &&
  "$BIN/bonnet-rasterize-to-icosphere" "$T/hand.ply" "$T/hand.a.ply" -o "$T/hand.h5" --quiet || bad "prepare"

# Round trip.
"$BIN/bonnet-cvt" "$T/hand.h5" -o "$T/cvt.ply" --quiet && ok || bad "cvt"
"$BIN/bonnet-cvt" "$T/hand.h5" -o "$T/cvt2.ply" --quiet
cmp -s "$T/cvt.ply" "$T/cvt2.ply" && ok || bad "cvt not deterministic"
"$BIN/bonnet-dirac-reconstruct" "$T/cvt.ply" -o "$T/rec.ply" --quiet && ok || bad "dirac-reconstruct"
"$BIN/bonnet-area-calibrate" "$T/rec.ply" -o "$T/final.ply" --quiet && ok || bad "area-calibrate"
"$BIN/bonnet-evaluate" "$T/hand.ply" "$T/final.ply" >"$T/eval.json" --quiet && ok || bad "evaluate"
"$BIN/bonnet-evaluate" "$T/final.ply" >"$T/valid.json" --quiet && ok || bad "evaluate, one mesh"
python3 - "$T" <<'PY' && ok || bad "round-trip figures"
import json, sys
t = sys.argv[1]
e = json.load(open(t + "/eval.json"))
rec = json.load(open(t + "/rec.ply.manifest.json"))["quality"]
cal = json.load(open(t + "/final.ply.manifest.json"))["quality"]
cvt = json.load(open(t + "/cvt.ply.manifest.json"))["quality"]
assert e["alignment"] == "pca+icp", e
# The rebuilt hand is embedded: one genus-0 component, outward, no face crossing another.
assert e["validity"]["valid"] and e["validity"]["self_intersections"] == 0, e["validity"]
assert json.load(open(t + "/valid.json")) == {"validity": e["validity"]}
assert 0.3 < e["willmore"] / e["willmore_reference"] < 1.5, e
assert e["chamfer_l1"] < 0.05, e
assert rec["relative_willmore"] < rec["relative_willmore_initial"], rec
assert all(k in rec["steps"][0] for k in ("eigenvalue", "eigen_residual", "factorization_seconds")), rec
assert cal["area_log_std_after"] < cal["area_log_std_before"], cal
assert cvt["fraction_min_angle_ge_25"] > 0.9, cvt
PY

# The tolerance resolved per target: 5e-3 for a tensor's target on a closed limb-free domain
# (blobby's cvt mesh), 1e-3 toward a surface of the domain's own tessellation and on the
# hand's limbed one; a tolerance given is kept.
"$BIN/bonnet-remesh" "$MESHES/blobby.off" -o "$T/blobby.ply" --target-vertices 1000 --quiet &&
  "$BIN/bonnet-conformal-map" "$T/blobby.ply" -o "$T/blobby.c.ply" --quiet &&
  "$BIN/bonnet-align" "$T/blobby.c.ply" --surface "$T/blobby.ply" -o "$T/blobby.a.ply" --quiet &&
  "$BIN/bonnet-rasterize-to-icosphere" "$T/blobby.ply" "$T/blobby.a.ply" -o "$T/blobby.h5" --quiet &&
  "$BIN/bonnet-cvt" "$T/blobby.h5" -o "$T/blobby.cvt.ply" --quiet &&
  "$BIN/bonnet-dirac-reconstruct" "$T/blobby.cvt.ply" -o "$T/blobby.rec.ply" --quiet &&
  "$BIN/bonnet-dirac-reconstruct" "$T/blobby.cvt.ply" -o "$T/blobby.rec3.ply" --tolerance 1e-3 --steps 2 --quiet &&
  "$BIN/bonnet-dirac-reconstruct" "$T/blobby.a.ply" --target-surface "$T/blobby.ply" -o "$T/blobby.direct.ply" \
    --steps 2 --quiet && ok || bad "blobby's flows"
python3 - "$T" <<'PY' && ok || bad "the resolved tolerance"
import json, sys
t = sys.argv[1]
q = lambda n: json.load(open("%s/%s.manifest.json" % (t, n)))["quality"]
b, hand = q("blobby.rec.ply"), q("rec.ply")
assert b["compressed_face_share"] < 0.0075 and b["tolerance"] == 5e-3, b
assert q("blobby.rec3.ply")["tolerance"] == 1e-3 and q("blobby.direct.ply")["tolerance"] == 1e-3
assert hand["tolerance"] == (5e-3 if hand["compressed_face_share"] < 0.0075 else 1e-3), hand
PY

# Direct reconstruction from the parameterization with the surface's own h, both operators.
for op in face vertex; do
  "$BIN/bonnet-dirac-reconstruct" "$T/hand.a.ply" --target-surface "$T/hand.ply" --operator $op -o "$T/$op.ply" --quiet && ok || bad "dirac $op"
  "$BIN/bonnet-evaluate" "$T/hand.ply" "$T/$op.ply" -o "$T/$op.json" --quiet && ok || bad "evaluate $op"
done
python3 - "$T" <<'PY' && ok || bad "face operator beats the vertex baseline"
import json, sys
t = sys.argv[1]
f, v = (json.load(open(t + "/%s.json" % op)) for op in ("face", "vertex"))
assert f["alignment"] == "procrustes" and "relative_willmore" in f, f
assert f["relative_willmore"] < v["relative_willmore"], (f, v)
PY

# place: the cvt mesh carried onto the hand lies on it; the flow runs toward it; a face's h at
# its centroid (--h-subdivision 1; the sphere's default is the mean over 9 points) keeps the
# same mesh.
"$BIN/bonnet-place" "$T/cvt.ply" "$T/hand.a.ply" "$T/hand.ply" -o "$T/placed.ply" --quiet && ok ||
  bad "place"
"$BIN/bonnet-evaluate" "$T/hand.ply" "$T/placed.ply" >"$T/placed.json" --quiet &&
  "$BIN/bonnet-dirac-reconstruct" "$T/cvt.ply" --target-surface "$T/placed.ply" -o "$T/toward.ply" \
    --steps 3 --quiet && ok || bad "evaluate / dirac-reconstruct toward the placed mesh"
"$BIN/bonnet-cvt" "$T/hand.h5" -o "$T/cvt1.ply" --h-subdivision 1 --quiet && ok || bad "cvt --h-subdivision"
python3 - "$T" <<'PY' && ok || bad "place figures"
import json, sys
t = sys.argv[1]
e = json.load(open(t + "/placed.json"))
q = json.load(open(t + "/placed.ply.manifest.json"))["quality"]
# On the surface: the chords between its vertices are all that separates them.
assert e["chamfer_l1"] < 0.003 and e["validity"]["valid"], e
assert 0 < q["relative_willmore_smoothed"] < q["relative_willmore"] < 2, q
assert 0 < q["area_log_std"] < 1 and q["willmore_surface"] > 0, q
auto, one = (json.load(open(t + f + ".manifest.json"))["quality"] for f in ("/cvt.ply", "/cvt1.ply"))
assert auto["vertices"] == one["vertices"], (auto, one)
PY

# Generated meshes against references (the set figures): two copies of the rebuilt hand, in
# another name's class, against the remeshed hand and the round trip's cvt mesh.
cp "$T/hand.ply" "$T/handA_000.ply" && cp "$T/cvt.ply" "$T/cvtB_000.ply"
"$BIN/bonnet-evaluate" --generated "$T/final.ply" "$T/rec.ply" --references "$T/handA_000.ply" \
  "$T/cvtB_000.ply" -o "$T/set.json" --quiet && ok || bad "evaluate --generated"
python3 - "$T/set.json" <<'PY' && ok || bad "set figures"
import json, sys
g = json.load(open(sys.argv[1]))["samples"]
assert g["count"] == 2 and abs(sum(g["class_mix"].values()) - 1) < 1e-9, g
assert sorted(g["class_mix"]) == ["cvtB", "handA"] and 0 < g["coverage"] <= 1, g
assert 0 < g["mmd"] < 0.1 and 0 <= g["one_nna"] <= 1, g
assert len(g["nearest"]) == 2 and all(n["reference"] in ("handA_000", "cvtB_000") for n in g["nearest"]), g
PY
"$BIN/bonnet-evaluate" --generated "$T/final.ply" "$T/rec.ply" --references "$T/handA_000.ply" \
  "$T/handA_000.ply" --nearest-only -o "$T/near.json" --quiet && ok || bad "evaluate --nearest-only"
python3 -c 'import json, sys; g = json.load(open(sys.argv[1]))["samples"]; assert len(g["nearest"]) == 2 and "coverage" not in g, g' \
  "$T/near.json" && ok || bad "nearest-only figures"

# Bad input: exit 3 / 4 with one line, no output left behind.
expect_exit 3 "fewer than 2 classes" "$BIN/bonnet-evaluate" --generated "$T/final.ply" "$T/rec.ply" \
  --references "$T/handA_000.ply" "$T/handA_000.ply" -o "$T/bad.ply"
expect_exit 3 "either A" "$BIN/bonnet-evaluate" "$T/hand.ply" --generated "$T/final.ply" \
  "$T/rec.ply" --references "$T/handA_000.ply" "$T/cvtB_000.ply" -o "$T/bad.ply"
expect_exit 3 "connectivity" "$BIN/bonnet-place" "$T/cvt.ply" "$T/cvt.ply" "$T/hand.ply" -o "$T/bad.ply"
expect_exit 3 "no face field" "$BIN/bonnet-place" "$T/hand.ply" "$T/hand.a.ply" "$T/hand.ply" -o "$T/bad.ply"
expect_exit 3 "subdivision" "$BIN/bonnet-cvt" "$T/hand.h5" --h-subdivision -1 -o "$T/bad.ply"
expect_exit 3 "points" "$BIN/bonnet-cvt" "$T/hand.h5" --density-scale 1e-3 -o "$T/bad.ply"
expect_exit 3 "points" "$BIN/bonnet-cvt" "$T/hand.h5" --density-scale 1e4 -o "$T/bad.ply"
: >"$T/empty.h5"
expect_exit 3 "empty.h5" "$BIN/bonnet-cvt" "$T/empty.h5" -o "$T/bad.ply"
# One inverse iteration per step cannot converge; ARPACK takes over and the flow goes on (a
# solve that fails even so is exit 4: tests/recon/test_dirac.cpp, tests/cli/test_stage_app.cpp).
"$BIN/bonnet-dirac-reconstruct" "$T/cvt.ply" --max-inverse-iterations 1 -o "$T/short.ply" --quiet &&
  python3 -c 'import json, sys; s = json.load(open(sys.argv[1]))["quality"]["steps"]; assert any(x["arpack_fallback"] for x in s), s' \
    "$T/short.ply.manifest.json" && ok || bad "the ARPACK fallback"
expect_exit 3 "no face field" "$BIN/bonnet-dirac-reconstruct" "$T/hand.ply" -o "$T/bad.ply"
expect_exit 3 "faces" "$BIN/bonnet-dirac-reconstruct" "$T/cvt.ply" --target-surface "$T/hand.ply" -o "$T/bad.ply"
expect_exit 3 "operator" "$BIN/bonnet-dirac-reconstruct" "$T/cvt.ply" --operator edge -o "$T/bad.ply"
expect_exit 3 "target_area" "$BIN/bonnet-area-calibrate" "$T/rec.ply" --target-areas "$T/hand.ply" -o "$T/bad.ply"
expect_exit 3 "mode" "$BIN/bonnet-area-calibrate" "$T/rec.ply" --mode other -o "$T/bad.ply"
ls "$T"/bad.ply* >/dev/null 2>&1 && bad "partial output" || ok
report
