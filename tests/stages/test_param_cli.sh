#!/usr/bin/env bash
# End-to-end checks of bonnet-conformal-map and bonnet-align.
# usage: test_param_cli.sh BIN_DIR MESH_DIR
set -u
BIN=$1
MESHES=$2
. "$(dirname "$0")/lib.sh"

json() { python3 -c "import json,sys; m=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

# Wrong topology: exit 3 naming genus and boundary count.
expect_exit 3 "genus 3, 0 boundary loops" "$BIN/bonnet-conformal-map" "$MESHES/elephant.off" -o "$T/e.ply"
expect_exit 3 "genus 1" "$BIN/bonnet-conformal-map" "$MESHES/knot.off" -o "$T/k.ply"
expect_exit 3 "7 boundary loops" "$BIN/bonnet-conformal-map" "$MESHES/pig.off" -o "$T/p.ply"
[ -e "$T/e.ply" ] && bad "output left behind" || ok

# A real sphere-like mesh through remesh -> conformal-map -> align.
"$BIN/bonnet-remesh" "$MESHES/hand.off" -o "$T/hand.ply" --target-vertices 2000 --quiet || bad "remesh"
if "$BIN/bonnet-conformal-map" "$T/hand.ply" -o "$T/hand.param.ply" --quiet; then
  ok
  [ "$(json "$T/hand.param.ply.manifest.json" 'm["quality"]["flipped_triangles"]')" = 0 ] && ok || bad "flips"
  [ "$(json "$T/hand.param.ply.manifest.json" 'm["quality"]["max_radius_error"] < 1e-9')" = True ] && ok || bad "radius"
else
  bad "conformal-map of hand"
fi
"$BIN/bonnet-align" "$T/hand.param.ply" --surface "$T/hand.ply" -o "$T/hand.al.ply" --mode canonical --quiet && ok || bad "align canonical"
[ "$(json "$T/hand.al.ply.manifest.json" 'm["quality"]["centering"]["final_mu"] <= 1e-8')" = True ] && ok || bad "mu"
# Rotation registration against itself: correlation ~1.
"$BIN/bonnet-align" "$T/hand.param.ply" --surface "$T/hand.ply" -o "$T/hand.reg.ply" --mode canonical \
  --reference "$T/hand.al.ply" --quiet && ok || bad "align with reference"
[ "$(json "$T/hand.reg.ply.manifest.json" 'm["quality"]["registration"]["correlation"] > 0.95')" = True ] && ok || bad "registration"

echo '{"vertices": [10, 500, 1500]}' >"$T/l.json"
"$BIN/bonnet-align" "$T/hand.param.ply" --surface "$T/hand.ply" -o "$T/hand.lm.ply" --mode landmarks --landmarks "$T/l.json" --quiet && ok || bad "landmarks"
[ "$(json "$T/hand.lm.ply.manifest.json" 'm["quality"]["landmark_error"] <= 1e-9')" = True ] && ok || bad "landmark error"
echo '{"points": [[0, 0, 0], [1, 1, 1], [-1, 0, 0]]}' >"$T/lp.json"
"$BIN/bonnet-align" "$T/hand.param.ply" --surface "$T/hand.ply" -o "$T/hand.lp.ply" --mode landmarks --landmarks "$T/lp.json" --quiet && ok || bad "landmark points"

# Bad input to align.
echo '{"vertices": [1, 2]}' >"$T/l2.json"
expect_exit 3 "needs 3 landmarks" "$BIN/bonnet-align" "$T/hand.param.ply" --surface "$T/hand.ply" -o "$T/x.ply" --mode landmarks --landmarks "$T/l2.json"
expect_exit 3 "not on the unit sphere" "$BIN/bonnet-align" "$T/hand.ply" --surface "$T/hand.ply" -o "$T/x.ply"
"$BIN/bonnet-remesh" "$MESHES/hand.off" -o "$T/hand2.ply" --target-vertices 1500 --quiet
expect_exit 3 "vertices" "$BIN/bonnet-align" "$T/hand.param.ply" --surface "$T/hand2.ply" -o "$T/x.ply"
expect_exit 3 "unknown --mode" "$BIN/bonnet-align" "$T/hand.param.ply" --surface "$T/hand.ply" -o "$T/x.ply" --mode sideways

# Disk: mushroom.
"$BIN/bonnet-remesh" "$MESHES/mushroom.off" -o "$T/m.ply" --target-vertices 2000 --quiet
"$BIN/bonnet-conformal-map" "$T/m.ply" -o "$T/m.param.ply" --quiet && ok || bad "disk map"
[ "$(json "$T/m.param.ply.manifest.json" 'm["quality"]["domain"]')" = disk ] && ok || bad "domain"
echo '{"vertices": [100, 900]}' >"$T/ld.json"
"$BIN/bonnet-align" "$T/m.param.ply" --surface "$T/m.ply" -o "$T/m.al.ply" --mode landmarks --landmarks "$T/ld.json" --quiet && ok || bad "disk landmarks"
[ "$(json "$T/m.al.ply.manifest.json" 'm["quality"]["landmark_error"] <= 1e-9')" = True ] && ok || bad "disk landmark error"
expect_exit 3 "requested but the mesh is" "$BIN/bonnet-conformal-map" "$T/m.ply" -o "$T/y.ply" --domain sphere
# Disk rotation registration against the canonical alignment of the same disk: correlation ~1;
# a sphere map is refused as a disk's reference.
"$BIN/bonnet-align" "$T/m.param.ply" --surface "$T/m.ply" -o "$T/m.can.ply" --quiet &&
  "$BIN/bonnet-align" "$T/m.param.ply" --surface "$T/m.ply" -o "$T/m.reg.ply" --reference "$T/m.can.ply" --quiet &&
  [ "$(json "$T/m.reg.ply.manifest.json" 'm["quality"]["registration"]["correlation"] > 0.95')" = True ] &&
  ok || bad "disk registration"
expect_exit 3 "is not a disk parameterization" "$BIN/bonnet-align" "$T/m.param.ply" --surface "$T/m.ply" -o "$T/x.ply" --reference "$T/hand.al.ply"

report
