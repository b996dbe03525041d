#!/usr/bin/env bash
# Rewrites pipelines/params/<stage>.json from the stages' own defaults (bonnet-<stage>
# --print-params), so the pipeline's parameter files are the defaults, listed in full.
# tests/stages/test_params.sh fails when they drift apart.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/bin}
for f in pipelines/params/*.json; do
  stage=$(basename "$f" .json)
  "$BIN/bonnet-$stage" --print-params >"$f.tmp" && mv "$f.tmp" "$f"
done
echo "update-params: $(ls pipelines/params/*.json | wc -l) files"
