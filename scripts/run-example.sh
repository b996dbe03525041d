#!/usr/bin/env bash
# The main job on the bundled data: installs dependencies, builds, and runs the pipeline on
# the example set (real meshes from libcgal-demo). Extra arguments go to make, e.g. FULL=1.
# Result: work/report/index.md and work/family/render/samples-curvature.png.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
make -f Makefile.pipeline -j"$(nproc)" "$@"
# The generative half on a generated family (examples/datasets/family.args): train the VAE,
# sample it, rebuild the samples as meshes.
make -f Makefile.pipeline -j"$(nproc)" WORK=work/family DATASET=generated generate "$@"
echo "run-example: report in work/report/index.md, generated samples in work/family/render/samples-curvature.png"
