#!/usr/bin/env bash
# End-to-end checks of bonnet-rasterize-to-icosphere and bonnet-stack.
# usage: test_raster_cli.sh BIN_DIR MESH_DIR
set -u
BIN=$1
MESHES=$2
. "$(dirname "$0")/lib.sh"
for m in hand mushroom; do
  "$BIN/bonnet-remesh" "$MESHES/$m.off" -o "$T/$m.ply" --target-vertices 1500 --quiet &&
    "$BIN/bonnet-conformal-map" "$T/$m.ply" -o "$T/$m.c.ply" --quiet &&
    "$BIN/bonnet-align" "$T/$m.c.ply" --surface "$T/$m.ply" -o "$T/$m.a.ply" --quiet || bad "prepare $m"
done
"$BIN/bonnet-rasterize-to-icosphere" "$T/hand.ply" "$T/hand.a.ply" -o "$T/hand.h5" --quiet && ok || bad "rasterize sphere"
"$BIN/bonnet-rasterize-to-icosphere" "$T/mushroom.ply" "$T/mushroom.a.ply" -o "$T/mushroom.h5" --quiet && ok || bad "rasterize disk"
h5ls "$T/hand.h5/representation" | grep -q "{320, 2, 32, 32}" && ok || bad "sphere shape"
h5ls "$T/mushroom.h5/representation" | grep -q "{2, 256, 256}" && ok || bad "disk shape"
h5dump -A "$T/hand.h5" | grep -q 'patch_half_width' && ok || bad "attributes"
# The manifest says how log density reached the grid: hand's map compresses limbs (IDW), the
# disk keeps IDW, a forced fit and the coordinate channels say so.
"$BIN/bonnet-rasterize-to-icosphere" "$T/hand.ply" "$T/hand.a.ply" -o "$T/handf.h5" --density-fit fit --quiet
"$BIN/bonnet-rasterize-to-icosphere" "$T/hand.ply" "$T/hand.a.ply" -o "$T/handc.h5" --channels coords --quiet
python3 - "$T" <<'PY' && ok || bad "manifest: compressed_face_share / density_grid"
import json, sys
q = lambda n: json.load(open(sys.argv[1] + "/" + n + ".h5.manifest.json"))["quality"]
assert q("hand")["density_grid"] == "idw" and q("hand")["compressed_face_share"] >= 0.0075, q("hand")
assert q("mushroom")["density_grid"] == "idw", q("mushroom")
assert q("handf")["density_grid"] == "fit" and q("handc")["density_grid"] == "none"
PY
"$BIN/bonnet-rasterize-to-icosphere" "$T/hand.ply" "$T/hand.a.ply" -o "$T/hand2.h5" --quiet
cmp -s "$T/hand.h5" "$T/hand2.h5" && ok || bad "not byte-identical"
"$BIN/bonnet-rasterize-to-icosphere" "$T/hand.ply" "$T/hand.a.ply" -o "$T/hand8.h5" --level 1 --patch 16 --quiet
h5ls "$T/hand8.h5/representation" | grep -q "{80, 2, 16, 16}" && ok || bad "level/patch options"

# Bad input: mismatched meshes, not on the sphere.
"$BIN/bonnet-remesh" "$MESHES/hand.off" -o "$T/hand_small.ply" --target-vertices 1000 --quiet
expect_exit 3 "vertices" "$BIN/bonnet-rasterize-to-icosphere" "$T/hand_small.ply" "$T/hand.a.ply" -o "$T/x.h5"
expect_exit 3 "not on the unit sphere" "$BIN/bonnet-rasterize-to-icosphere" "$T/hand.ply" "$T/hand.ply" -o "$T/x.h5"

# Stack: names, shape, and bad files.
"$BIN/bonnet-stack" "$T/hand.h5" "$T/hand2.h5" -o "$T/stack.h5" --quiet && ok || bad "stack"
h5ls "$T/stack.h5/representation" | grep -q "{2, 320, 2, 32, 32}" && ok || bad "stack shape"
h5dump -d /names "$T/stack.h5" | grep -q '"hand2"' && ok || bad "stack names"
expect_exit 3 "differs" "$BIN/bonnet-stack" "$T/hand.h5" "$T/mushroom.h5" -o "$T/y.h5"
head -c 3000 "$T/hand.h5" >"$T/cut.h5"
expect_exit 3 "cut.h5" "$BIN/bonnet-stack" "$T/hand.h5" "$T/cut.h5" -o "$T/y.h5"
: >"$T/empty.h5"
expect_exit 3 "not an HDF5 file" "$BIN/bonnet-stack" "$T/empty.h5" -o "$T/y.h5"
[ -e "$T/y.h5" ] && bad "partial output" || ok

# Pictures of tensors: a raster of each domain and a stack (one row per item, one h range).
for m in hand mushroom stack; do
  "$BIN/bonnet-render" --tensor "$T/$m.h5" -o "$T/$m.png" --tensor-height 120 --quiet &&
    python3 - "$T/$m.png" "$m" <<'PY' && ok || bad "render --tensor $m"
import json, struct, sys
png, m = sys.argv[1:]
head = open(png, "rb").read(24)
assert head[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
w, h = struct.unpack(">II", head[16:24])
q = json.load(open(png + ".manifest.json"))["quality"]
assert (q["width"], q["height"]) == (w, h), (q, w, h)
assert q["domain"] == ("disk" if m == "mushroom" else "sphere"), q
assert q["channels"] == ["h", "log_density"], q
assert len(q["items"]) == (2 if m == "stack" else 1), q
assert 0 < q["h_range"] <= max(abs(q["channel_min"][0]), q["channel_max"][0]), q
assert q["channel_min"][1] < q["channel_max"][1], q
PY
done
"$BIN/bonnet-render" --tensor "$T/stack.h5" --index 1 -o "$T/one.png" --tensor-height 120 --quiet &&
  python3 -c "import json,sys; q=json.load(open(sys.argv[1]))['quality']; assert q['items']==['hand2'], q" "$T/one.png.manifest.json" && ok || bad "render --tensor --index"
expect_exit 3 "index 2 outside its 2 items" "$BIN/bonnet-render" --tensor "$T/stack.h5" --index 2 -o "$T/z.png"
expect_exit 3 "not an HDF5 file" "$BIN/bonnet-render" --tensor "$T/hand.ply" -o "$T/z.png"
expect_exit 3 "not both" "$BIN/bonnet-render" "$T/hand.ply" --tensor "$T/hand.h5" -o "$T/z.png"
[ -e "$T/z.png" ] && bad "partial picture" || ok
report
