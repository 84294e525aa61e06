#!/usr/bin/env bash
# Time LAMMPS on the configuration, time step and skin of edwards' benchmark; prints one line of JSON.
#
#   run_lammps.sh DATAFILE MODEL DT SKIN STEPS [SHEAR_ERATE]
#
#   DATAFILE     LAMMPS data file, SI units, atom_style sphere (id type diameter density x y z),
#                periodic box, optional Velocities section (id vx vy vz wx wy wz)
#   MODEL        frictional | frictionless
#   DT           time step [s];  SKIN  neighbour skin [m];  STEPS  timed steps (after the warm-up)
#   SHEAR_ERATE  optional simple-shear rate [1/s] (fix deform xy erate ..., remap v)
#
# Environment: LMP (executable, default lmp), LAMMPS_WARMUP (untimed steps, default 100),
#   LAMMPS_MU (default 0.3), LAMMPS_COR (tsuji restitution-like coefficient, default 0.5),
#   LAMMPS_RAMP (with SHEAR_ERATE: yes (default) = the file's velocities are peculiar, as edwards
#   writes them, and the profile vx = erate*(y - y_mid) is added; no = they are lab-frame, kept as they are),
#   LAMMPS_KEEP (directory: keep LAMMPS's screen output there).
set -euo pipefail

die() { echo "run_lammps.sh: $*" >&2; exit 1; }
usage() { sed -n '4,11p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

[[ $# -eq 5 || $# -eq 6 ]] || usage
data=$1 model=$2 dt=$3 skin=$4 steps=$5 erate=${6:-0}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
input=$here/bench.in
lmp=${LMP:-lmp}
warmup=${LAMMPS_WARMUP:-100}
mu=${LAMMPS_MU:-0.3}
cor=${LAMMPS_COR:-0.5}

num='^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?$'
[[ -r $data ]] || die "cannot read data file '$data'"
case $model in frictional|frictionless) ;; *) die "MODEL must be frictional or frictionless, not '$model'";; esac
for v in dt skin mu cor erate; do [[ ${!v} =~ $num ]] || die "$v must be a number, not '${!v}'"; done
awk -v a="$dt" -v b="$skin" 'BEGIN { exit !(a > 0 && b > 0) }' || die "DT and SKIN must be positive"
[[ $steps =~ ^[1-9][0-9]*$ ]] || die "STEPS must be a positive integer, not '$steps'"
[[ $warmup =~ ^[0-9]+$ ]] || die "LAMMPS_WARMUP must be a non-negative integer, not '$warmup'"
[[ -r $input ]] || die "missing LAMMPS input $input"
command -v "$lmp" >/dev/null 2>&1 ||
  die "LAMMPS executable '$lmp' not found (Debian/Ubuntu: apt-get install -y lammps; or set LMP=/path/to/lmp)"

case ${LAMMPS_RAMP:-yes} in
  yes) ramp=1 ;; no) ramp=0 ;;
  *) die "LAMMPS_RAMP must be yes or no, not '${LAMMPS_RAMP}'" ;;
esac

data_abs=$(cd "$(dirname "$data")" && pwd)/$(basename "$data")
[[ $data_abs != *[[:space:]\$\"\']* ]] || die "data file path must not contain blanks, quotes or \$ (LAMMPS -var): '$data_abs'"
work=$(mktemp -d "${TMPDIR:-/tmp}/run_lammps.XXXXXX")
trap 'rm -rf "$work"' EXIT
screen=$work/screen.txt

# One MPI rank, one thread: plain lmp, no mpirun. Run inside $work so LAMMPS drops no files here.
set +e
(cd "$work" && OMP_NUM_THREADS=1 "$lmp" -in "$input" -log none -nocite -screen "$screen" \
   -var data "$data_abs" -var model "$model" -var dt "$dt" -var skin "$skin" -var steps "$steps" \
   -var erate "$erate" -var ramp "$ramp" -var warmup "$warmup" -var mu "$mu" -var cor "$cor" \
   </dev/null >"$work/stdout.txt" 2>&1)
rc=$?
set -e
if [[ -n ${LAMMPS_KEEP:-} ]]; then
  mkdir -p "$LAMMPS_KEEP" 2>/dev/null || true
  cp "$screen" "$work/stdout.txt" "$LAMMPS_KEEP"/ 2>/dev/null || true
fi

loop=$(grep '^Loop time of' "$screen" 2>/dev/null | tail -n 1 || true)
if [[ $rc -ne 0 ]] || grep -q '^ERROR' "$screen" "$work/stdout.txt" 2>/dev/null || [[ -z $loop ]]; then
  echo "run_lammps.sh: LAMMPS run failed (exit status $rc); last output:" >&2
  { grep -h -E '^(ERROR|WARNING)' "$screen" "$work/stdout.txt" 2>/dev/null; tail -n 15 "$screen" 2>/dev/null
    tail -n 5 "$work/stdout.txt"; } >&2 || true
  exit 1
fi
# "Loop time of T on P procs for N steps with M atoms"
read -r T P N M < <(awk '{ print $4, $6, $9, $12 }' <<<"$loop")
[[ $N == "$steps" ]] || die "timed run did $N steps, expected $steps"
neigh=$(grep '^Ave neighs/atom' "$screen" | tail -n 1 | awk '{ print $NF }')
builds=$(grep '^Neighbor list builds' "$screen" | tail -n 1 | awk '{ print $NF }')
dangerous=$(grep '^Dangerous builds' "$screen" | tail -n 1 | awk '{ print $NF }')
cpus=$(awk '/^Cpus_allowed_list/ { print $2 }' /proc/self/status 2>/dev/null || true)
version=$(sed -n '1s/^LAMMPS (\(.*\))[[:space:]]*$/\1/p' "$screen")
[[ -n $version ]] || version=unknown
[[ $dangerous == 0 ]] || echo "run_lammps.sh: warning: $dangerous dangerous neighbour-list builds" >&2

awk -v model="$model" -v M="$M" -v N="$N" -v T="$T" -v P="$P" -v neigh="${neigh:-0}" -v ver="$version" \
    -v dt="$dt" -v skin="$skin" -v erate="$erate" -v builds="${builds:-0}" -v dang="${dangerous:-0}" \
    -v ramp="$ramp" -v cpus="${cpus:-unknown}" 'BEGIN {
  printf "{\"model\":\"%s\",\"atoms\":%d,\"steps\":%d,\"loop_seconds\":%.9g,\"atom_steps_per_second\":%.6g,",
         model, M, N, T, (T > 0 ? N * M / T : 0)
  printf "\"neighbours_per_atom\":%.6g,\"lammps_version\":\"%s\",", neigh, ver
  printf "\"procs\":%d,\"dt\":%.9g,\"skin\":%.9g,\"shear_erate\":%s,\"shear_ramp\":%s,", P, dt, skin,
         (erate + 0 != 0 ? sprintf("%.9g", erate) : "null"), (erate + 0 != 0 ? (ramp ? "true" : "false") : "null")
  printf "\"neighbour_builds\":%d,\"dangerous_builds\":%d,\"cpus_allowed\":\"%s\"}\n", builds, dang, cpus
}'
