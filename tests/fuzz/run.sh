#!/usr/bin/env bash
# Fuzz every reader of outside input with libFuzzer (Debian: clang, libfuzzer-14-dev, libclang-rt-14-dev).
# usage: tests/fuzz/run.sh [SECONDS_PER_READER] [BUILD_DIR]      (default 60 s each, build-fuzz)
# Seeds come from the shipped files (protocols/*.toml, tests' configurations) and from a short run of
# this build (packings, a checkpoint payload). Crashes are written to BUILD_DIR/crashes/<reader>/.
set -euo pipefail
cd "$(dirname "$0")/../.."
secs=${1:-60}
b=${2:-build-fuzz}
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
CC=clang CXX=clang++ cmake -S . -B "$b" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEDWARDS_FUZZ=ON -DBUILD_TESTING=OFF \
  -DCMAKE_CXX_FLAGS="$san -fsanitize=fuzzer-no-link" -DCMAKE_EXE_LINKER_FLAGS="$san" > "$b.cmake.log"
cmake --build "$b" -j2 --target edwards_cli fuzz_scene fuzz_configuration fuzz_tracer_csv fuzz_checkpoint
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
  echo "== fuzz_$r: $secs s"
  "$b/tests/fuzz/fuzz_$r" -max_total_time="$secs" -max_len=65536 -rss_limit_mb=4096 -artifact_prefix="$b/crashes/$r/" \
    -print_final_stats=1 "$corpus/$r" 2>&1 | grep -E "^#|stat::number_of_executed_units|ERROR|SUMMARY|Done" | tail -5 \
    || status=1
  if ls "$b/crashes/$r"/* >/dev/null 2>&1; then echo "fuzz_$r: crashes in $b/crashes/$r"; status=1; fi
done
exit $status
