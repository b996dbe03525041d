#!/usr/bin/env bash
# One source per option: for every stage, --help, pipelines/params/<stage>.json and the
# manifest's "params" list the same options with the same defaults. Each stage runs once on
# small real inputs (the hand, 400 vertices), with its pipeline params file, and its manifest
# must equal --print-params given the same arguments.
# usage: test_params.sh REPO_ROOT BIN_DIR MESH_DIR
set -u
ROOT=$1 BIN=$2 MESHES=$3
. "$(dirname "$0")/lib.sh"
P=$ROOT/pipelines/params

. "$(dirname "$0")/stage_commands.sh"
# Flags of --help that are not parameters: common ones and a few stage switches.
NOT_PARAMS="help version output params print-params threads quiet surface json inputs resume describe
  stack generated references nearest-only"

for s in $ORDER; do
  stage_built "$s" || continue
  exe=$BIN/bonnet-$s
  [ -f "$P/$s.json" ] && ok || { bad "$s: no pipelines/params/$s.json"; continue; }
  # shellcheck disable=SC2086
  $exe ${CMD[$s]} --params "$P/$s.json" --quiet || { bad "$s: run failed"; continue; }
  $exe ${CMD[$s]} --params "$P/$s.json" --print-params >"$T/$s.given.json" || bad "$s: --print-params"
  $exe --print-params >"$T/$s.defaults.json" || bad "$s: --print-params (defaults)"
  $exe --help >"$T/$s.help" || bad "$s: --help"
  out=$(echo ${CMD[$s]} | sed -E 's/.*-o ([^ ]+).*/\1/')
  manifest=$out.manifest.json
  [ -d "$out" ] && manifest=$(ls "$out"/*.manifest.json | grep -E "model.pt|samples.json|blends.json" | head -1)
  python3 - "$s" "$P/$s.json" "$T/$s.defaults.json" "$T/$s.given.json" "$manifest" "$T/$s.help" \
    "$NOT_PARAMS" <<'PY' && ok || bad "$s: options disagree"
import json, re, sys
stage, pipeline, defaults, given, manifest, helpfile, not_params = sys.argv[1:]
pipe, dflt, gvn = (json.load(open(p)) for p in (pipeline, defaults, given))
man = json.load(open(manifest))["params"]
errors = []
if pipe != dflt:
    errors.append("pipelines/params differs from the defaults: %s vs %s" % (pipe, dflt))
if man != gvn:
    errors.append("manifest params %s != --print-params %s" % (man, gvn))
# --help: "  --flag TYPE=default   help" (the default is left out for empty strings)
helps = {}
for line in open(helpfile):
    m = re.match(r"\s+(?:-\w,)?--([a-z0-9-]+)(?:\s+([A-Z]+)(?:=(\S+))?)?", line)
    if m:
        helps[m.group(1).replace("-", "_")] = m.group(3)
skip = set(n.replace("-", "_") for n in not_params.split())
for key in set(helps) - skip - set(dflt):
    errors.append("--%s is in --help but not a parameter" % key)
for key, value in dflt.items():
    if key not in helps:
        errors.append("parameter %s is not in --help" % key)
        continue
    shown = helps[key]
    if isinstance(value, str):
        ok = (shown or "") == value
    elif isinstance(value, bool):
        ok = shown in ("true", "false", "1", "0") and (shown in ("true", "1")) == value
    elif isinstance(value, list):  # CLI11 shows a list's default as [a,b]
        ok = shown == "[" + ",".join(map(str, value)) + "]"
    else:
        ok = shown is not None and float(shown) == float(value)
    if not ok:
        errors.append("--%s: --help shows %r, the default is %r" % (key, shown, value))
if errors:
    print(stage + ": " + "; ".join(errors))
    sys.exit(1)
PY
done

# --params is repeatable (later files win, flags win over all); unknown enum names from a file
# are invalid input like on the command line.
echo '{"iterations": 7, "tolerance": 0.5}' >"$T/p1.json"
echo '{"iterations": 8}' >"$T/p2.json"
got=$("$BIN/bonnet-cvt" --params "$T/p1.json" --params "$T/p2.json" --tolerance 0.25 --print-params |
  python3 -c 'import json, sys; j = json.load(sys.stdin); print(j["iterations"], j["tolerance"])')
[ "$got" = "8 0.25" ] && ok || bad "layered params: $got"
echo '{"operator": "edge"}' >"$T/op.json"
expect_exit 3 "unknown value 'edge'" "$BIN/bonnet-dirac-reconstruct" "$T/v.ply" --params "$T/op.json" -o "$T/bad.ply"
echo '{"iterationz": 8}' >"$T/typo.json"
expect_exit 2 "unknown parameter 'iterationz'" "$BIN/bonnet-cvt" "$T/x.h5" --params "$T/typo.json" -o "$T/bad.ply"

# FULL=1's overlay holds only keys that differ from the base files.
for f in "$ROOT"/pipelines/params-full/*.json; do
  python3 - "$f" "$P/$(basename "$f")" <<'PY' && ok || bad "$(basename "$f"): overlay repeats the base"
import json, sys
over, base = (json.load(open(p)) for p in sys.argv[1:])
assert all(k in base and base[k] != v for k, v in over.items()), (over, base)
PY
done
report
