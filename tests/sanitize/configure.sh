#!/usr/bin/env bash
# Configure BUILD_DIR for AddressSanitizer and UndefinedBehaviorSanitizer; shared by tests/sanitize/run.sh
# and tests/fuzz/run.sh so that CI compiles the sanitized library once for both. With `tsan`: for
# ThreadSanitizer instead (EDWARDS_SANITIZE_THREAD=ON, same compiler and optimisation).
# usage: tests/sanitize/configure.sh BUILD_DIR [fuzz|tsan]
# The compiler is clang when installed (SANITIZE_CXX=g++ to choose g++). With `fuzz` (clang only) the
# build also gets the libFuzzer harnesses (EDWARDS_FUZZ=ON) and the coverage instrumentation they need;
# the tests run in it too, but the instrumentation of every comparison makes long runs several times
# slower, so only the reduced set (tests/sanitize/run.sh ci) is run in such a build.
# -O1 keeps the build short and the reports exact; asserts stay on (no NDEBUG): the hot loops' own
# checks run here and nowhere else. SANITIZE_CMAKE_ARGS adds cmake arguments (e.g.
# -DCMAKE_CXX_COMPILER_LAUNCHER=ccache).
set -euo pipefail
cd "$(dirname "$0")/../.."
b=${1:?usage: tests/sanitize/configure.sh BUILD_DIR [fuzz]}
cxx=${SANITIZE_CXX:-$(command -v clang++ >/dev/null 2>&1 && echo clang++ || echo g++)}
case $cxx in
  clang++*) cc=clang ;;
  *) cc=gcc ;;
esac
# Without MPI: the Release build covers the ranks; this one checks that a build without them works and
# refuses mpirun (cli:ranks_without_mpi).
extra=(-DEDWARDS_FUZZ=OFF -DCMAKE_CXX_FLAGS= -DEDWARDS_SANITIZE=ON -DEDWARDS_SANITIZE_THREAD=OFF -DEDWARDS_MPI=OFF)
if [ "${2:-}" = tsan ]; then
  extra=(-DEDWARDS_FUZZ=OFF -DCMAKE_CXX_FLAGS= -DEDWARDS_SANITIZE=OFF -DEDWARDS_SANITIZE_THREAD=ON -DEDWARDS_MPI=OFF)
elif [ "${2:-}" = fuzz ]; then
  [ $cc = clang ] || { echo "tests/sanitize/configure.sh: fuzzing needs clang (apt-get install clang)" >&2; exit 2; }
  extra=(-DEDWARDS_FUZZ=ON -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link -DEDWARDS_SANITIZE=ON -DEDWARDS_SANITIZE_THREAD=OFF -DEDWARDS_MPI=OFF)
fi
mkdir -p "$b"
# shellcheck disable=SC2086
CC=$cc CXX=$cxx cmake -S . -B "$b" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" "${extra[@]}" ${SANITIZE_CMAKE_ARGS:-} \
  > "$b/configure.log" || { cat "$b/configure.log"; exit 1; }
