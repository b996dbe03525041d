#!/usr/bin/env bash
# Configures and builds Bonnet (Release) into build/; every stage lands in build/bin/.
# Extra arguments go to the CMake configure step. BUILD_TARGET=stages builds only what the
# pipeline runs (no tests or benches).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$(nproc)" --target "${BUILD_TARGET:-all}"
