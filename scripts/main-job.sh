#!/usr/bin/env bash
# The README's main job: installs what is missing, builds the crush program, and runs the most
# complete pipeline stage that exists.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh build test bench plot

jobs=$(nproc 2>/dev/null || echo 2)
export CMAKE_BUILD_PARALLEL_LEVEL=$jobs
cmake --preset release >/dev/null
cmake --build --preset release --target crush_cli
build/bin/crush --version
