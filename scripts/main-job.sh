#!/usr/bin/env bash
# The README's main job: installs what is missing, builds the crush program, and runs the paper's
# Monte Carlo campaign on the default particle with its Weibull fit:
#   600 diametral tests of the paper's particle (500 sub-spheres of radius 0.03 mm in a 0.6 mm
#   sphere, bonds at YADE interaction factor 1.1), bond strengths rectified N(500 kPa, 700 kPa),
#   each test a fresh bond sample; the event-driven solver with bond moments (docs/campaign.md
#   says why, docs/speed-accuracy.md what it costs in accuracy).
# Results go to runs/paper/ (results.csv written as tests finish, summary.json, convergence.csv,
# survival.csv and the plots). Running it again continues an interrupted campaign (--resume) and
# re-prints the fit of a finished one. Extra arguments are passed to `crush campaign`
# (e.g. `bash scripts/main-job.sh --tests 100 --out runs/short`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh build test bench plot   # the release preset configures tests and benchmarks too

jobs=$(nproc 2>/dev/null || echo 2)
export CMAKE_BUILD_PARALLEL_LEVEL=$jobs
cmake --preset release >/dev/null
cmake --build --preset release --target crush_cli
build/bin/crush --version
build/bin/crush campaign --tests 600 --seed 1 --out runs/paper --resume "$@"
