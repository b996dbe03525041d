#!/usr/bin/env bash
# End-to-end checks of bonnet-remesh: outputs + manifest on success; exit 3 and a one-line
# message naming the file on bad input, with nothing written.
# usage: test_remesh_cli.sh BONNET_REMESH MESH_DIR
set -u
BIN=$1
MESHES=$2
SCHEMA=$(dirname "$0")/../../schemas/manifest.schema.json
. "$(dirname "$0")/lib.sh"

expect_reject() {  # name file fragment
  local name=$1 file=$2 fragment=$3
  "$BIN" "$file" -o "$T/$name.ply" --target-vertices 500 --quiet 2>"$T/err" >/dev/null
  local rc=$?
  local lines; lines=$(wc -l <"$T/err")
  if [ "$rc" -ne 3 ]; then bad "$name: exit $rc, expected 3"; return; fi
  if [ "$lines" -ne 1 ]; then bad "$name: $lines stderr lines, expected 1"; return; fi
  grep -q -- "$file" "$T/err" || { bad "$name: message does not name the file: $(cat "$T/err")"; return; }
  grep -q -- "$fragment" "$T/err" || { bad "$name: message lacks '$fragment': $(cat "$T/err")"; return; }
  ls "$T/$name.ply"* >/dev/null 2>&1 && { bad "$name: left output behind"; return; }
  ok
}

: >"$T/empty.off"
head -c 200 "$MESHES/cow.off" >"$T/truncated.off"
printf 'OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n' >"$T/nan.off"
printf 'OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n' >"$T/nonmanifold.off"
expect_reject empty "$T/empty.off" "empty"
expect_reject truncated "$T/truncated.off" "truncated"
expect_reject nan "$T/nan.off" "NaN"
expect_reject nonmanifold "$T/nonmanifold.off" "non-manifold"
expect_reject missing "$T/does-not-exist.off" "cannot open"

# Usage errors exit 2; --version exits 0.
"$BIN" --target-vertices 10 >/dev/null 2>&1; [ $? -eq 2 ] && ok || bad "missing args: expected exit 2"
"$BIN" --version >/dev/null 2>&1 && ok || bad "--version failed"

# A real mesh through the stage with a params file; flags override the file.
echo '{"target_vertices": 900, "equalize_iterations": 20}' >"$T/p.json"
if "$BIN" "$MESHES/hand.off" -o "$T/out/hand.ply" --params "$T/p.json" --target-vertices 1200 --quiet; then
  ok
  [ -s "$T/out/hand.ply" ] && ok || bad "no output mesh"
  M="$T/out/hand.ply.manifest.json"
  [ -s "$M" ] && ok || bad "no manifest"
  python3 - "$M" "$T/out/hand.ply" "$SCHEMA" <<'PY' && ok || bad "manifest content"
import hashlib, json, sys
m = json.load(open(sys.argv[1]))
schema = json.load(open(sys.argv[3]))
try:
    import jsonschema
    jsonschema.validate(m, schema)
    jsonschema.validate(m["quality"], schema["$defs"]["remesh_quality"] | {"$defs": schema["$defs"]})
except ImportError:  # no validator installed: check the required keys by hand
    assert all(k in m for k in schema["required"]), m.keys()
assert m["stage"] == "remesh", m["stage"]
assert m["params"]["target_vertices"] == 1200, m["params"]
assert m["params"]["equalize_iterations"] == 20
q = m["quality"]
assert abs(q["vertices"] - 1200) <= 60, q["vertices"]
assert q["output"]["genus"] == 0 and q["hausdorff_relative"] < 0.02, q
assert m["outputs"][0]["sha256"] == hashlib.sha256(open(sys.argv[2], "rb").read()).hexdigest()
assert m["inputs"][0]["path"].endswith("hand.off")
PY
  ls "$T/out/"*.tmp.* >/dev/null 2>&1 && bad "temporary left behind" || ok
  # Same input and parameters: byte-identical output.
  "$BIN" "$MESHES/hand.off" -o "$T/out/hand2.ply" --params "$T/p.json" --target-vertices 1200 --quiet
  cmp -s "$T/out/hand.ply" "$T/out/hand2.ply" && ok || bad "output not deterministic"
else
  bad "remesh of hand.off failed"
fi

report
