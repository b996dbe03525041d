#!/usr/bin/env bash
# The main job on the bundled data: installs dependencies, builds, and runs the pipeline on
# the example set (real meshes from libcgal-demo). Extra arguments (variable settings, e.g.
# FULL=1) reach every make.
# Result: work/report/index.html (and index.md): the bundled shapes' round trips, density
# remeshing and the cow-bull interpolation; the generated family's VAE samples, latent
# interpolation and latent clustering.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
BUILD_TARGET=stages scripts/build.sh
# The generative half on a generated family (examples/datasets/family.args: train the
# curvature VAE and the coordinate VAE, sample, interpolate and cluster, rebuild as meshes)
# beside the bundled shapes with the applications that need no model, sharing the cores; then
# the report of both (pipelines/run-example.mk).
make -f pipelines/run-example.mk -j"$(nproc)" "$@"
echo "run-example: report in work/report/index.html (and index.md)"
