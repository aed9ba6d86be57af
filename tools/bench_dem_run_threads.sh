#!/usr/bin/env bash
# Issue 6, threads: the whole `ssdrag-dem run` of the paper's full cases (the DEM, the force series, snapshots,
# checkpoints and the on-the-fly averaging that gives omega per CV: what a campaign runs) on 1 and on 2 threads,
# interleaved on this machine, and whether the two run files hold the same data (h5diff of every group; the root
# attributes `threads` and `created` differ by design).
#
#   tools/bench_dem_run_threads.sh [--cases "5 10 15"] [--repeat K] [--build-dir DIR] [--out DIR]
#
# --repeat K   K rounds (default 1), each round runs every case on 1 then 2 threads; the table has one row per
#              case and round (this machine is noisy: compare within a row)
# Needs: cmake, ninja, g++, hdf5-tools (h5diff, h5ls), /usr/bin/time (package time). ~1 min per case and round.
set -euo pipefail
CALLER=$(pwd)
cd "$(dirname "$0")/.."
ROOT=$(pwd)
# --build-dir and --out name directories as usual: relative to where the script is called from.
from_caller() { case "$1" in /*) printf '%s\n' "$1" ;; *) printf '%s\n' "$CALLER/$1" ;; esac; }
CASES="5 10 15"
REPEAT=1
BUILD="$ROOT/build-fast"
OUT=/tmp/ssdrag_bench_run_threads
while [ $# -gt 0 ]; do
  case "$1" in
    --cases) CASES=$2; shift 2 ;;
    --repeat) REPEAT=$2; shift 2 ;;
    --build-dir) BUILD=$(from_caller "$2"); shift 2 ;;
    --out) OUT=$(from_caller "$2"); shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
[ -x /usr/bin/time ] || { echo "/usr/bin/time not found: apt-get install -y time" >&2; exit 1; }
command -v h5diff >/dev/null || { echo "h5diff not found: apt-get install -y hdf5-tools" >&2; exit 1; }

# A new build directory without the calibration (not needed here); an existing one (--build-dir build) keeps
# its options: configuring it with SSDRAG_BUILD_CALIBRATE=OFF would drop the calibration from it.
if [ -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD" >/dev/null
else
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSSDRAG_BUILD_CALIBRATE=OFF >/dev/null
fi
cmake --build "$BUILD" -j2 --target ssdrag-dem >/dev/null
DEM="$BUILD/dem/ssdrag-dem"
mkdir -p "$OUT"

wall_of() { awk '/Elapsed \(wall clock\)/ {n=split($8,a,":"); s=0; for(i=1;i<=n;i++) s=s*60+a[i]; printf "%.2f", s}' "$1"; }
maxrss_mib() { awk '/Maximum resident set size/ {printf "%.0f", $6/1024}' "$1"; }
same_data() {  # every top-level group of two run files identical (and there are groups to compare)
  local g groups
  groups=$(h5ls "$1" | awk '{print $1}') || { echo "UNREADABLE ($1)"; return; }
  [ -n "$groups" ] || { echo "NO GROUPS ($1)"; return; }
  for g in $groups; do
    h5diff "$1" "$2" "/$g" "/$g" >/dev/null || { echo "DIFFERENT (/$g)"; return; }
  done
  echo identical
}

echo
echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| case | round | 1 thread [s] | 2 threads [s] | 1 / 2 | peak MiB 1 / 2 | run files |"
echo "|---|---|---|---|---|---|---|"
for k in $(seq 1 "$REPEAT"); do
  for r in $CASES; do
    CASE="$ROOT/data/cases/paper_db$r.toml"
    for t in 1 2; do
      /usr/bin/time -v -o "$OUT/time_db${r}_$t.txt" "$DEM" run "$CASE" -o "$OUT/db${r}_$t.h5" --threads "$t" \
        --progress none > "$OUT/log_db${r}_$t.txt"
    done
    W1=$(wall_of "$OUT/time_db${r}_1.txt"); W2=$(wall_of "$OUT/time_db${r}_2.txt")
    M1=$(maxrss_mib "$OUT/time_db${r}_1.txt"); M2=$(maxrss_mib "$OUT/time_db${r}_2.txt")
    awk -v r="$r" -v k="$k" -v w1="$W1" -v w2="$W2" -v m1="$M1" -v m2="$M2" -v same="$(same_data "$OUT/db${r}_1.h5" "$OUT/db${r}_2.h5")" \
      'BEGIN { printf "| d_b = %s d_s | %d | %.2f | %.2f | %.2fx | %d / %d | %s |\n", r, k, w1, w2, w1 / w2, m1, m2, same }'
  done
done
echo
echo "wall times of the whole program (case build, DEM, output, averaging, run file); raw outputs: $OUT"
