#!/usr/bin/env bash
# The pipeline's noise floor for one generated class at a given resolution: how much of a held-out
# tensor is reproducible at all. N shapes of CLASS (bonnet-generate-family, random poses, input
# icosphere level 5) are remeshed to VERTICES, mapped, registered to the first (align
# --reference) and rasterized at patch P. Every fifth shape is held out and sampled again: the
# same input remeshed with one more remeshing iteration, mapped, registered to its own
# registered map (so only the sampling differs) and rasterized. bonnet-evaluate-latent --train
# then prints the held-out MSE of the training mean, the class mean, PCA and the sampled-again
# tensors in train-vae's normalized units (1 = the channel's mean; the class's own variance,
# since there is one class). A decoder cannot be asked to do better than the last row.
# usage: bench/bench_noise_floor.sh [BIN_DIR] [CLASS] [VERTICES] [P] [N] [JOBS]
set -euo pipefail
bin=$(cd "${1:-build/bin}" && pwd)
class=${2:-sulcal}
vertices=${3:-1000}
patch=${4:-8}
count=${5:-25}
jobs=${6:-2}
out=$(mktemp -d)
[ "${KEEP:-0}" = 1 ] && echo "bench_noise_floor: keeping $out" >&2 || trap 'rm -rf "$out"' EXIT
cd "$(dirname "$0")/.."
"$bin/bonnet-generate-family" -o "$out/meshes" --classes "$class" --per-class "$count" \
  --random-pose --seed 7 --level 5
iterations=$("$bin/bonnet-remesh" --print-params --params pipelines/params/remesh.json |
  python3 -c 'import json, sys; print(json.load(sys.stdin)["iterations"])')
first=${class}_000
# One shape: remesh (EXTRA: more flags), map, align (canonical, or to REF), rasterize.
one() {
  local n=$1 tag=$2 ref=$3
  shift 3
  "$bin/bonnet-remesh" "$out/meshes/$n.off" -o "$out/$n.$tag.r.ply" --params pipelines/params/remesh.json \
    --target-vertices "$vertices" --quiet "$@"
  "$bin/bonnet-conformal-map" "$out/$n.$tag.r.ply" -o "$out/$n.$tag.c.ply" --quiet
  "$bin/bonnet-align" "$out/$n.$tag.c.ply" --surface "$out/$n.$tag.r.ply" -o "$out/$n.$tag.a.ply" \
    --quiet ${ref:+--reference "$ref"}
  "$bin/bonnet-rasterize-to-icosphere" "$out/$n.$tag.r.ply" "$out/$n.$tag.a.ply" -o "$out/$n.$tag.h5" \
    --patch "$patch" --quiet
}
export -f one
export bin out vertices patch
one "$first" own ""
names=$(cd "$out/meshes" && ls ./*.off | sed 's|^\./||; s|\.off$||')
echo "$names" | grep -v "^$first$" | xargs -P "$jobs" -I{} bash -c 'one {} own "$0"' "$out/$first.own.a.ply"
held=$(echo "$names" | awk -F_ '($NF + 1) % 5 == 0')
echo "$held" | xargs -P "$jobs" -I{} bash -c 'one {} again "$0/{}.own.a.ply" --iterations "$1"' \
  "$out" "$((iterations + 1))"
stack() {
  local target=$1 tag=$2
  shift 2
  local files=() list=""
  for n in "$@"; do
    files+=("$out/$n.$tag.h5")
    list+="${list:+,}$n"
  done
  "$bin/bonnet-stack" "${files[@]}" --names "$list" -o "$out/$target.h5" --quiet
}
# shellcheck disable=SC2046
stack train own $(echo "$names" | grep -vxF "$held")
# shellcheck disable=SC2046
stack test own $held
# shellcheck disable=SC2046
stack again again $held
"$bin/bonnet-evaluate-latent" --stack "$out/test.h5" --train "$out/train.h5" --pca-dims 8,1000 \
  --compare "$out/again.h5" --quiet | python3 -c '
import json, sys
j = json.load(sys.stdin)["predictors"]
print("%s: %d vertices, P = %s, %d training / %d held-out shapes; held-out MSE (h, log density)" % (
    sys.argv[1], int(sys.argv[2]), sys.argv[3], j["train_count"], j["test_count"]))
for r in j["rows"]:
    name = "sampled again (noise floor)" if r["predictor"].endswith("again.h5") else r["predictor"]
    print("  %-32s %s" % (name, "  ".join("%.3f" % v for v in r["mse"].values())))
' "$class" "$vertices" "$patch"
