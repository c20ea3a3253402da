#!/usr/bin/env bash
# The README's test command: installs what is missing, then builds and runs every test:
# the release build (unit, static, compile-fail, package-consumer, CLI and example tests) and
# the AddressSanitizer + UndefinedBehaviorSanitizer build of the whole suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh build test bench plot

jobs=$(nproc 2>/dev/null || echo 2)
export CMAKE_BUILD_PARALLEL_LEVEL=$jobs CTEST_PARALLEL_LEVEL=$jobs
start=$(date +%s)
step() { echo; echo "=== $* ($(( $(date +%s) - start )) s) ==="; }

step "release build and tests"
cmake --workflow --preset release
step "sanitizer build (ASan + UBSan) and tests"
cmake --workflow --preset sanitize
step "all tests passed"
