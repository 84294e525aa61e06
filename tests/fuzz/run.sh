#!/usr/bin/env bash
# Fuzz every reader of outside input with libFuzzer (Debian: clang, libfuzzer-14-dev, libclang-rt-14-dev).
# usage: tests/fuzz/run.sh [SECONDS_PER_READER] [BUILD_DIR]      (default 60 s each, build-fuzz)
# Seeds come from the shipped files (protocols/*.toml, tests' configurations) and from a short run of
# this build (packings, a checkpoint payload). Crashes are written to BUILD_DIR/crashes/<reader>/; the
# exit status is 1 if this run found one (a crash, a leak, a sanitizer report, an input slower than
# 20 s, an allocation past 1 GB) or if an input of tests/fuzz/regressions/<reader>/ fails again. JOBS (default 2) is the build parallelism. The corpus in BUILD_DIR/corpus grows from run to run.
# FUZZ_RUNS=K (CI): K inputs per reader from libFuzzer seed 1 instead of a time budget, so that a run on a
# fresh clone tries the same inputs every time (CI cannot fail by chance on a bug found by luck; the
# exploratory, time-budgeted runs are what finds new bugs, and each finding becomes a regression input).
set -euo pipefail
cd "$(dirname "$0")/../.."
secs=${1:-60}
b=${2:-build-fuzz}
# ASan + UBSan with clang (CI runs SANITIZE_FUZZ=1 tests/sanitize/run.sh ci in the same directory first:
# one sanitized build for both).
SANITIZE_CXX=clang++ bash tests/sanitize/configure.sh "$b" fuzz
cmake --build "$b" -j"${JOBS:-2}" --target edwards_cli fuzz_scene fuzz_configuration fuzz_tracer_csv fuzz_checkpoint
corpus="$b/corpus"
mkdir -p "$corpus"/{scene,configuration,tracer_csv,checkpoint}
cp protocols/*.toml "$corpus/scene/"
if [ ! -e "$corpus/configuration/seed.xyz" ]; then
  "$b/edwards" run protocols/prepare.toml --out "$b/seedrun" --overwrite --quiet \
    --set prepare.n=8 --set prepare.replicas=1 --set prepare.frictional=false --set 'prepare.pressures_MPa=[10]'
  cp "$b"/seedrun/packings/*.xyz "$corpus/configuration/seed.xyz"
  cp "$b"/seedrun/packings/*.data "$corpus/configuration/seed.data"
fi
printf 'particle,t,z\n0,0,0\n0,0.5,0.1\n0,1,0.3\n1,0,1\n1,0.5,0.9\n1,1,1.2\n' > "$corpus/tracer_csv/seed.csv"
printf 'particle,frame,z\n0,0,0\n0,1,0.1\n0,2,0.3\n' > "$corpus/tracer_csv/frames.csv"
if [ ! -e "$corpus/checkpoint/seed.bin" ]; then  # a real job checkpoint without its 13-byte trailer
  cat > "$b/ck.toml" <<'SCENE'
protocol = "anneal"
seed = 3
[prepare]
n = 8
pressure_MPa = 10
[anneal]
energy_unit = "seed"
steps_scale = 0.0001
replicas = 1
threads = 1
[anneal.trunk]
T_star = 3.4e-2
T_aux = 3e-8
[anneal.trunk.equilibrate]
steps = 40_000_000
[anneal.branches.path3.cool]
steps = 40_000_000
T_aux = 3e-14
SCENE
  "$b/edwards" run "$b/ck.toml" --out "$b/ckrun" --overwrite --quiet --set anneal.checkpoint_seconds=0.001 &
  pid=$!
  for _ in $(seq 200); do ls "$b"/ckrun/checkpoint/*.ckpt >/dev/null 2>&1 && break; sleep 0.05; done
  kill -TERM $pid 2>/dev/null || true; wait $pid || true
  f=$(ls "$b"/ckrun/checkpoint/*.ckpt 2>/dev/null | head -1)
  if [ -n "$f" ]; then head -c -13 "$f" > "$corpus/checkpoint/seed.bin"; else echo "no checkpoint seed made" >&2; fi
fi
status=0
for r in scene configuration tracer_csv checkpoint; do
  mkdir -p "$b/crashes/$r"
  touch "$b/crashes/$r/.started"  # findings of this run are the artifacts newer than this
  log="$b/crashes/$r/last.log"
  # Inputs that once crashed a reader or made it slow or huge (tests/fuzz/regressions/<reader>/) first.
  if ls tests/fuzz/regressions/$r/* >/dev/null 2>&1; then
    echo "== fuzz_$r: the regression inputs"
    if ! "$b/tests/fuzz/fuzz_$r" -timeout=20 -rss_limit_mb=4096 -malloc_limit_mb=1024 \
         -artifact_prefix="$b/crashes/$r/regression-" tests/fuzz/regressions/$r/* \
         > "$log" 2>&1; then
      status=1
      tail -n 60 "$log"
    fi
  fi
  if [ -n "${FUZZ_RUNS:-}" ]; then budget="-runs=$FUZZ_RUNS -seed=1"; echo "== fuzz_$r: $FUZZ_RUNS inputs from seed 1"
  else budget="-max_total_time=$secs"; echo "== fuzz_$r: $secs s"; fi
  if "$b/tests/fuzz/fuzz_$r" $budget -timeout=20 -max_len=65536 -rss_limit_mb=4096 -malloc_limit_mb=1024 \
       -report_slow_units=20 -artifact_prefix="$b/crashes/$r/" -print_final_stats=1 "$corpus/$r" > "$log" 2>&1; then
    grep -E "^#[0-9]+ *DONE|stat::number_of_executed_units" "$log" | tail -2 || true
  else
    status=1
    tail -n 60 "$log"
  fi
  new=$(find "$b/crashes/$r" -type f -newer "$b/crashes/$r/.started" ! -name last.log)
  if [ -n "$new" ]; then echo "fuzz_$r: finding(s), see $log:"; echo "$new"; status=1; fi
done
exit $status
