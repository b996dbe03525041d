#!/usr/bin/env bash
# Regenerates the pipeline tables of docs/results.md from a finished run of the main job
# (default: work/, as scripts/run-example.sh leaves it). The other tables of results.md are
# benchmark and test figures, each stamped where it was measured.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 pipelines/results.py --work "${1:-work}" --doc docs/results.md
