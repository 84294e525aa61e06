#!/bin/bash
# perf_table.sh OUT [BUILD]: every figure of the performance issue in one sitting, LAMMPS beside edwards in
# the same bench runs, so that the README's table can be written from one machine state (run it on an
# otherwise idle machine; the VM's timings move by up to 30% with the host's load).
#   force and shear: N = 1000, 64000, 10^6, frictionless and frictional, one thread pinned to cpu 0 and two
#                    threads (the speed-up column), LAMMPS (Debian's lmp) on the same configuration;
#   sampler:         the flat-sampler step against a plain step, N = 200 and 1000, thread CPU time;
#   scale:           prepare + shear of 10^6 spheres (shear_1e6_quick.toml), its wall time and peak RSS.
# Each command's output goes to OUT/NAME.log, the commit and the load to OUT/machine.txt.
# BUILD (default build) must hold the Release build; the bench target is built if missing.
set -eu
OUT=${1:?usage: perf_table.sh OUT [BUILD]}
BUILD=${2:-build}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$OUT"
cmake --build "$BUILD" --target bench edwards_cli -j2 > "$OUT/build.log"
BENCH=$BUILD/tests/bench/edwards_bench
EDWARDS=$BUILD/edwards
{
    echo "commit $(git -C "$ROOT" rev-parse --short HEAD)$(git -C "$ROOT" diff --quiet || echo ' (dirty)')"
    echo "date $(date -u +%FT%TZ)"
    echo "nproc $(nproc)"
    echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
    command -v lmp > /dev/null && echo "lammps: $(lmp -h | grep -m1 Simulator)" || echo "lammps: not installed"
} > "$OUT/machine.txt"
step() {
    local name=$1
    shift
    echo "== $name: $*" | tee -a "$OUT/machine.txt"
    "$@" > "$OUT/$name.log" 2>&1 || echo "   FAILED (exit $?), see $OUT/$name.log" | tee -a "$OUT/machine.txt"
}
step force_1000_64000 "$BENCH" force --sizes 1000 64000 --lammps --cpu 0 --threads 2
step force_1e6 "$BENCH" force --sizes 1000000 --lammps --cpu 0 --threads 2
step shear_1000_64000 "$BENCH" shear --sizes 1000 64000 --lammps --cpu 0 --threads 2 --teff-strain 0
step shear_1e6 "$BENCH" shear --sizes 1000000 --lammps --cpu 0 --threads 2 --teff-strain 0
step sampler "$BENCH" sampler --sizes 200 1000 --cpu 0 --cpu-clock
step tile_1e6 "$BENCH" tile --tiles 10 --out "$OUT/tiled_1e6.data"
step scale_1e6 /usr/bin/time -v "$EDWARDS" run "$ROOT/protocols/shear_1e6_quick.toml" --out "$OUT/shear_1e6" \
    --overwrite --set prepare.from="$OUT/tiled_1e6.data"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$OUT/machine.txt"
grep -h "Maximum resident set size\|Elapsed (wall clock)" "$OUT/scale_1e6.log" >> "$OUT/machine.txt" || true
cat "$OUT/machine.txt"
