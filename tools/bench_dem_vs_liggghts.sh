#!/usr/bin/env bash
# Issue 6 benchmark: ssdrag's fast DEM path (1 and 2 threads) against LIGGGHTS 3.8 (one rank) on the paper's
# stream cases, side by side on this machine, from the very same initial state (the LIGGGHTS deck and data
# file are written from ssdrag's build_case).
#
#   tools/bench_dem_vs_liggghts.sh [--fraction F | --full] [--cases "5 10 15"] [--build-dir DIR] [--out DIR]
#                                  [--reference]
#
# --fraction F   run F x 0.2 s of each case (default 0.1 = 20 ms = 80,000 steps: the stream front reaches the
#                big sphere after 10 ms, so fractions below 0.05 see no contact at all)
# --full         the full 0.2 s (800,000 steps; LIGGGHTS needs ~10 min per case on one rank)
# --reference    also time ssdrag's reference engine (1 thread; ~40-70 ns per particle-step: slow)
# Needs: cmake, ninja, g++ (Debian), liggghts (apt-get install -y liggghts), /usr/bin/time (package time).
# Prints a Markdown table: case, particles, steps, wall times, ratios, ns per particle-step, peak memory, and
# the mean force on the big sphere from LIGGGHTS and from ssdrag.
set -euo pipefail
CALLER=$(pwd)
cd "$(dirname "$0")/.."
ROOT=$(pwd)
# --build-dir and --out name directories as usual: relative to where the script is called from.
from_caller() { case "$1" in /*) printf '%s\n' "$1" ;; *) printf '%s\n' "$CALLER/$1" ;; esac; }
FRACTION=0.1
CASES="5 10 15"
BUILD="$ROOT/build-fast"
OUT=/tmp/ssdrag_bench_dem
REFERENCE=0
while [ $# -gt 0 ]; do
  case "$1" in
    --fraction) FRACTION=$2; shift 2 ;;
    --full) FRACTION=1; shift ;;
    --cases) CASES=$2; shift 2 ;;
    --build-dir) BUILD=$(from_caller "$2"); shift 2 ;;
    --out) OUT=$(from_caller "$2"); shift 2 ;;
    --reference) REFERENCE=1; shift ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
command -v liggghts >/dev/null || { echo "liggghts not found: apt-get install -y liggghts" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "/usr/bin/time not found: apt-get install -y time" >&2; exit 1; }

# A new build directory without the calibration (not needed here); an existing one (--build-dir build) keeps
# its options: configuring it with SSDRAG_BUILD_CALIBRATE=OFF would drop the calibration from it.
if [ -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD" >/dev/null
else
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSSDRAG_BUILD_CALIBRATE=OFF >/dev/null
fi
cmake --build "$BUILD" -j2 --target bench_dem_fast_case >/dev/null
BENCH="$BUILD/benchmarks/dem/bench_dem_fast_case"
mkdir -p "$OUT"

field() { sed -n "s/.*\b$1=\([^ ]*\).*/\1/p" <<<"$2"; }                         # key=value from a line
maxrss_mib() { awk '/Maximum resident set size/ {printf "%.0f", $6/1024}' "$1"; }
wall_of() { awk '/Elapsed \(wall clock\)/ {n=split($8,a,":"); s=0; for(i=1;i<=n;i++) s=s*60+a[i]; printf "%.2f", s}' "$1"; }

echo
echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, $(free -g | awk '/Mem:/ {print $2}') GiB; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "fraction of 0.2 s: $FRACTION"
echo
echo "| case | particles | steps | LIGGGHTS 1 rank [s] | ours 1 thr [s] | ours 2 thr [s] | LIGGGHTS / ours 1 | LIGGGHTS / ours 2 | ours 1 / ours 2 | ns/particle-step LIGGGHTS / ours 1 / ours 2 | peak MiB LIGGGHTS / ours | mean F_z LIGGGHTS [N] | mean F_z ours [N] | 1 vs 2 thr |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for r in $CASES; do
  CASE="$ROOT/data/cases/paper_db$r.toml"
  D="$OUT/db$r"
  mkdir -p "$D/liggghts"
  "$BENCH" "$CASE" --fraction "$FRACTION" --liggghts-deck "$D/liggghts"
  ( cd "$D/liggghts" && rm -f force.txt && /usr/bin/time -v liggghts -in in.deck -screen screen.txt -log log.txt \
      2> time.txt >/dev/null ) || { echo "LIGGGHTS failed, see $D/liggghts/screen.txt" >&2; exit 1; }
  LW=$(wall_of "$D/liggghts/time.txt"); LM=$(maxrss_mib "$D/liggghts/time.txt")
  LFZ=$(awk '!/^#/ {print $4}' "$D/liggghts/force.txt" | tail -1)
  O1=$(/usr/bin/time -v -o "$D/time1.txt" "$BENCH" "$CASE" --fraction "$FRACTION" --engine fast --threads 1)
  O2=$(/usr/bin/time -v -o "$D/time2.txt" "$BENCH" "$CASE" --fraction "$FRACTION" --engine fast --threads 2)
  echo "$O1" > "$D/ours1.txt"; echo "$O2" > "$D/ours2.txt"
  W1=$(wall_of "$D/time1.txt"); W2=$(wall_of "$D/time2.txt"); M1=$(maxrss_mib "$D/time1.txt")
  N=$(field particles "$O1"); S=$(field steps "$O1")
  F1=$(field mean_fz_N "$O1"); F2=$(field mean_fz_N "$O2")
  SAME=$([ "$F1" = "$F2" ] && echo identical || echo DIFFERENT)
  awk -v r="$r" -v n="$N" -v s="$S" -v lw="$LW" -v w1="$W1" -v w2="$W2" -v lm="$LM" -v m1="$M1" -v lf="$LFZ" \
      -v f1="$F1" -v same="$SAME" 'BEGIN {
    ps = n * s;
    printf "| d_b = %s d_s | %d | %d | %.1f | %.2f | %.2f | %.0fx | %.0fx | %.2fx | %.1f / %.3f / %.3f | %d / %d | %.4e | %.4e | %s |\n",
      r, n, s, lw, w1, w2, lw / w1, lw / w2, w1 / w2, 1e9 * lw / ps, 1e9 * w1 / ps, 1e9 * w2 / ps, lm, m1, lf, f1, same }'
  if [ "$REFERENCE" = 1 ]; then
    OR=$("$BENCH" "$CASE" --fraction "$FRACTION" --engine reference --threads 1)
    echo "$OR" > "$D/reference1.txt"
    echo "|   reference engine, 1 thread: $(field wall_s "$OR") s, $(field ns_per_particle_step "$OR") ns/particle-step, mean F_z $(field mean_fz_N "$OR") N |"
  fi
done
echo
echo "wall times include start-up (case build, deck read); ours: bench_dem_fast_case (engine only, no output files)."
echo "raw outputs: $OUT"
