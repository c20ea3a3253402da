#!/usr/bin/env bash
# scripts/fuzz.sh [runs]: builds the libFuzzer targets of fuzz/ with clang (ASan + UBSan) in
# build-fuzz/ and runs each one for a bounded number of executions (default 20000) from seed
# corpora made of tests/data and fuzz/seeds. Exits non-zero when a target finds a crash, a leak, a
# timeout or a broken contract; the input that did it is left in build-fuzz/artifacts/<target>/
# (replay: build-fuzz/bin/<target> <file>). Environment: FUZZ_JOBS targets at a time (default 2),
# FUZZ_SECONDS wall-time cap per target (default 300), CRUSH_FUZZ_NO_DEPS=1 skips install-deps.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
runs=${1:-20000}
jobs=${FUZZ_JOBS:-2}
# libFuzzer's seed: fixed by default so that a run is reproducible (the same binary and corpus
# make the same mutations; a code change alters the coverage feedback, hence the inputs tried);
# FUZZ_SEED=0 lets libFuzzer pick one (exploring, not CI).
fuzz_seed=${FUZZ_SEED:-1}
[[ "$fuzz_seed" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: FUZZ_SEED must be a number, got '$fuzz_seed'" >&2; exit 2; }
seconds=${FUZZ_SECONDS:-300}
[[ "$runs" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: runs must be a number, got '$runs'" >&2; exit 2; }
[ "${CRUSH_FUZZ_NO_DEPS:-0}" = 1 ] || bash scripts/install-deps.sh build fuzz

build=$root/build-fuzz
targets=(fuzz_csv fuzz_agglomerate_csv fuzz_stl fuzz_obj fuzz_weibull fuzz_cli)
start=$(date +%s)

cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS=-O1 \
  -DCRUSH_BUILD_FUZZ=ON -DCRUSH_BUILD_TESTS=OFF -DCRUSH_BUILD_EXAMPLES=OFF -DCRUSH_BUILD_BENCHMARKS=OFF >/dev/null
# Tests, examples and benchmarks are off: "all" is the fuzz targets, built in parallel (naming the
# targets one by one would build them one after the other).
cmake --build "$build" --parallel "$(nproc 2>/dev/null || echo 2)"
built=$(date +%s)

# ---- seed corpora (fresh each run, so that a run is reproducible from the seeds alone) -------
corpus=$build/corpus
rm -rf "$corpus" "$build/artifacts" "$build/logs"
for t in "${targets[@]}"; do mkdir -p "$corpus/$t" "$build/artifacts/$t"; done
mkdir -p "$build/logs"
cp tests/data/weibull/*.csv tests/data/weibull/plain.txt tests/data/grains/*.csv "$corpus/fuzz_csv/"
g=tests/data/grains
{ cat $g/small60_spheres.csv; printf '\0'; cat $g/small60_bonds.csv; } >"$corpus/fuzz_agglomerate_csv/small60"
{ cat $g/small60_spheres.csv; printf '\0'; cat $g/small60_bonds_cohesion.csv; } >"$corpus/fuzz_agglomerate_csv/small60_cohesion"
printf 'x,y,z,r\n0,0,0,1e-5\n2e-5,0,0,1e-5\n0,2e-5,0,1e-5\n\0i,j,normal_strength_N,shear_strength_N\n0,1,0.5,0.5\n2,0,0,1\n' \
  >"$corpus/fuzz_agglomerate_csv/three"
printf '0,0,0,1\n3,0,0,1\n\0001,0\n' >"$corpus/fuzz_agglomerate_csv/no_header"
cp tests/data/meshes/icosphere3_binary.stl "$corpus/fuzz_stl/"
cp tests/data/meshes/icosphere2.obj "$corpus/fuzz_obj/"
cp fuzz/seeds/cli/*.txt "$corpus/fuzz_cli/"
# Inputs that once failed (regressions: each is run first, every time).
cp fuzz/seeds/stl/* "$corpus/fuzz_stl/"
cp fuzz/seeds/weibull/* "$corpus/fuzz_weibull/"
cp fuzz/seeds/agglomerate/* "$corpus/fuzz_agglomerate_csv/"
cp fuzz/seeds/obj/* "$corpus/fuzz_obj/"
/usr/bin/env python3 - "$corpus" <<'EOF'
# Small meshes (a tetrahedron, a cube with quads and negative indices) and Weibull samples as
# raw numbers: byte 0 the flags of fuzz_weibull.cpp, then little-endian doubles or floats.
import csv, os, struct, sys
corpus = sys.argv[1]
tet = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
with open(os.path.join(corpus, "fuzz_stl", "tetra_ascii.stl"), "w") as f:
    f.write("solid tetra\n")
    for a, b, c in faces:
        f.write("  facet normal 0 0 0\n    outer loop\n")
        for v in (a, b, c):
            f.write("      vertex %g %g %g\n" % tet[v])
        f.write("    endloop\n  endfacet\n")
    f.write("endsolid tetra\n")
with open(os.path.join(corpus, "fuzz_stl", "tetra_binary.stl"), "wb") as f:
    f.write(b"solid but binary".ljust(80, b" ") + struct.pack("<I", len(faces)))
    for tri in faces:
        f.write(struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *tet[v]) for v in tri) + b"\0\0")
with open(os.path.join(corpus, "fuzz_obj", "tetra.obj"), "w") as f:
    f.write("# tetrahedron\n" + "".join("v %g %g %g\n" % p for p in tet))
    f.write("".join("f %d %d %d\n" % tuple(i + 1 for i in t) for t in faces))
with open(os.path.join(corpus, "fuzz_obj", "cube.obj"), "w") as f:
    f.write("o cube\n" + "".join("v %d %d %d 1\n" % (x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)))
    f.write("vn 0 0 1\nf -8/1/1 -6/2/1 -5/3/1 -7/4/1\nf 1 2 4 3\nf 5 7 8 6\nf 1 5 6 2\nf 3 4 8 7\nf 2 6 8 4\n")
def column(path, name):
    with open(path) as f:
        rows = [r for r in csv.DictReader(l for l in f if not l.startswith("#"))]
    return rows, [float(r[name]) for r in rows]
rows, s = column("tests/data/weibull/strengths.csv", "strength")
for flags, name in ((0, "mle"), (4, "ls_hazen"), (4 | 8 | 32, "ls_mean_rank_x_on_y"), (64, "sizes"), (128, "bootstrap")):
    data = s[:30] if flags & 128 else s
    with open(os.path.join(corpus, "fuzz_weibull", name), "wb") as f:
        f.write(bytes([flags]) + b"".join(struct.pack("<d", v) for v in data))
with open(os.path.join(corpus, "fuzz_weibull", "float"), "wb") as f:
    f.write(bytes([1]) + b"".join(struct.pack("<f", v) for v in s))
rows, c = column("tests/data/weibull/censored.csv", "strength")
with open(os.path.join(corpus, "fuzz_weibull", "censored"), "wb") as f:  # the low bit of the last byte: censored
    out = bytearray([2])
    for r, v in zip(rows, c):
        b = bytearray(struct.pack("<d", v))
        b[7] = (b[7] & 0xFE) | (1 if r.get("censored", "0").strip() in ("1", "true") else 0)
        out += b
    f.write(bytes(out))
with open(os.path.join(corpus, "fuzz_weibull", "extremes"), "wb") as f:
    f.write(bytes([0]) + b"".join(struct.pack("<d", v) for v in (5e-324, 1e-300, 1.0, 1.0000000000000002, 1e300, 1.7976931348623157e308)))
EOF
dict=$build/cli.dict
{ cat fuzz/cli.dict; grep -ohE '"--[a-z0-9-]+"' examples/cli/*.cpp examples/cli/*.hpp | sort -u; } >"$dict"

# ---- run ----------------------------------------------------------------------------------
run_one() {
  local t=$1 extra=()
  [ "$t" = fuzz_cli ] && extra=(-dict="$dict")
  local t0=$(date +%s)
  if "$build/bin/$t" "$corpus/$t" -seed="$fuzz_seed" -runs="$runs" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=3072 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/artifacts/$t/" "${extra[@]}" \
      >"$build/logs/$t.log" 2>&1; then
    echo "fuzz: $t: $(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$build/logs/$t.log" | grep -oE '[0-9]+$') executions, $(( $(date +%s) - t0 )) s, ok"
  else
    echo "fuzz: $t FAILED ($(( $(date +%s) - t0 )) s); log: $build/logs/$t.log; inputs: $(ls "$build/artifacts/$t" | tr '\n' ' ')"
    tail -n 40 "$build/logs/$t.log" | sed 's/^/    /'
    return 1
  fi
}
export -f run_one
export build corpus runs seconds dict fuzz_seed
status=0
printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one {}' || status=1
echo "fuzz: build $(( built - start )) s, runs $(( $(date +%s) - built )) s ($runs executions per target, $jobs at a time)"
exit $status
