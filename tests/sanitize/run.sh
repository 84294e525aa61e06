#!/usr/bin/env bash
# Build with AddressSanitizer and UndefinedBehaviorSanitizer (EDWARDS_SANITIZE=ON) and run tests under them.
# usage: tests/sanitize/run.sh [ci|full|tsan] [BUILD_DIR]       (default: ci, build-sanitize; tsan: build-tsan)
#   ci    the readers and loaders (CI runs this on every push): the unit_io (archives, checkpoint CRC,
#         atomic files, HDF5), unit_scene, unit_neighbor, unit_sampler (sampler checkpoints) and
#         unit_enumerate programs, unit_protocol's checkpoint, evaluation-cache and rank-transfer tests,
#         unit_cli's bad-input tests, the refusal of mpirun by this build (built without MPI), and
#         unit_core (the thread team and replica threads: 2 s here); only the programs these need are built
#   full  the whole suite (README: "Sanitizers and fuzzing")
#   tsan  ThreadSanitizer instead, in its own build: the unit_core programs (the system-thread team of
#         core/SystemThreads and the replica threads of core/Parallel) and unit_contact's thread tests
#         (the threaded force pass, list build, rebuild test and integrators, bitwise against one thread);
#         only the programs these need are built
# tests/sanitize/configure.sh chooses the compiler and flags; SANITIZE_FUZZ=1 configures the build for
# tests/fuzz/run.sh as well (CI: one sanitized build for both). JOBS (default 2) is the build and ctest
# parallelism. A sanitizer finding makes its process exit 86, so a test that expects the CLI to exit 1
# or 2 cannot mistake a finding for the refusal it expects.
set -euo pipefail
cd "$(dirname "$0")/../.."
mode=${1:-ci}
jobs=${JOBS:-2}
if [ "$mode" = tsan ]; then
  b=${2:-build-tsan}
  bash tests/sanitize/configure.sh "$b" tsan
else
  b=${2:-build-sanitize}
  bash tests/sanitize/configure.sh "$b" "$([ "${SANITIZE_FUZZ:-0}" = 1 ] && echo fuzz || true)"
fi
case $mode in
  ci)
    targets=(--target edwards_cli test_unit_io test_unit_scene test_unit_neighbor test_unit_sampler
             test_unit_enumerate test_unit_protocol test_unit_cli test_unit_core)
    # Left to the full run: unit_contact's force-thread tests (90 s and more each here; the tsan mode
    # runs them under ThreadSanitizer), the long sweeps of unit_neighbor (2-17 s each in Release, 2 min
    # and more here) and unit_cli's resume tests; and the Lees-Edwards gradient check of unit_sampler, which
    # imposes a strain of 0.37 on a packing jammed in a periodic box and so depends on that packing:
    # the one clang -O1 prepares has a pair overlapping past the limit across the sheared boundary.
    select=(-R '^(unit_io|unit_scene|unit_neighbor|unit_sampler|unit_enumerate|unit_core):|^unit_protocol:.*([Cc]heckpoint|evaluation cache|from bytes|result bytes)|^unit_cli:.*(refuses|bad)|^cli:ranks_without_mpi$'
            -E 'Displacement criterion|Lees-Edwards box at many strains|gradient across sheared')
    ;;
  full) targets=(); select=() ;;
  tsan)
    targets=(--target edwards_cli test_unit_core test_unit_contact)
    select=(-R '^unit_core:|^unit_contact:force threads')
    ;;
  *) echo "usage: tests/sanitize/run.sh [ci|full|tsan] [BUILD_DIR]" >&2; exit 2 ;;
esac
cmake --build "$b" -j"$jobs" "${targets[@]}"
export ASAN_OPTIONS=${ASAN_OPTIONS:-exitcode=86:detect_leaks=1:strict_string_checks=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-exitcode=86:halt_on_error=1:print_stacktrace=1}
export TSAN_OPTIONS=${TSAN_OPTIONS:-exitcode=86:halt_on_error=1:second_deadlock_stack=1}
ctest --test-dir "$b" --output-on-failure -j"$jobs" "${select[@]}"
