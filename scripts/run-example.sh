#!/usr/bin/env bash
# The main job on the bundled data: installs dependencies, builds, and runs the pipeline on
# the example set (real meshes from libcgal-demo). Extra arguments go to make, e.g. FULL=1.
# Result: work/report/index.html (and index.md): the bundled shapes' round trips, density
# remeshing and the cow-bull interpolation; the generated family's VAE samples, latent
# interpolation and latent clustering.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
# The generative half on a generated family (examples/datasets/family.args): train the
# curvature VAE and the coordinate VAE, sample, interpolate and cluster, rebuild as meshes;
# every map's free rotation fixed by its Willmore moment frame (docs/stages/align.md).
make -f Makefile.pipeline -j"$(nproc)" WORK=work/family DATASET=generated ALIGN_ROTATION=willmore \
  generate latent-interpolation clustering "$@"
# The bundled shapes, with the applications that need no model; the report shows the
# family's applications too.
make -f Makefile.pipeline -j"$(nproc)" all density interpolation REPORT_ALSO=work/family "$@"
echo "run-example: report in work/report/index.html (and index.md)"
