#!/usr/bin/env bash
# The main job on the bundled data: installs dependencies, builds, and runs the pipeline on
# the example set (real meshes from libcgal-demo). Extra arguments go to make, e.g. FULL=1.
# Result: work/report/index.md.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
make -f Makefile.pipeline -j"$(nproc)" "$@"
echo "run-example: report in work/report/index.md"
