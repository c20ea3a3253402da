#!/usr/bin/env bash
# The README's test command: installs what is missing, then builds and runs every test:
# the release build (unit, static, compile-fail, package-consumer, CLI and example tests), the
# AddressSanitizer + UndefinedBehaviorSanitizer build of the whole suite, a short fuzz run of the
# readers, the Weibull fits and the option parsing (scripts/fuzz.sh), and ThreadSanitizer on the
# tests labelled 'threads'.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh build test bench plot docs

jobs=$(nproc 2>/dev/null || echo 2)
export CMAKE_BUILD_PARALLEL_LEVEL=$jobs CTEST_PARALLEL_LEVEL=$jobs
start=$(date +%s)
step() { echo; echo "=== $* ($(( $(date +%s) - start )) s) ==="; }

step "release build and tests"
cmake --workflow --preset release
step "sanitizer build (ASan + UBSan) and tests"
cmake --workflow --preset sanitize

step "fuzz targets (libFuzzer + ASan + UBSan, ${CRUSH_FUZZ_RUNS:-20000} executions each)"
bash scripts/install-deps.sh fuzz
CRUSH_FUZZ_NO_DEPS=1 bash scripts/fuzz.sh "${CRUSH_FUZZ_RUNS:-20000}"

step "ThreadSanitizer build and the tests labelled 'threads'"
# The label is carried by the campaign's unit tests (tests/unit/campaign/link.cmake), so only
# their executable is built, not the whole tree.
cmake --preset tsan >/dev/null
cmake --build --preset tsan --target test_campaign
ctest --preset tsan
step "all tests passed"
