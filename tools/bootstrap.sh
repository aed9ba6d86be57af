#!/usr/bin/env bash
# Fresh Debian 12 machine -> installed dependencies -> Release build -> the main job or the test suite.
#   bash tools/bootstrap.sh main   install, build, run the main job (tools/main_job.sh)
#   bash tools/bootstrap.sh test   install, build, run the whole CTest suite, then the threaded parts
#                                  under ThreadSanitizer (a second build in BUILD-tsan), then the same-bits
#                                  checks in a -march=native build (BUILD-native) and across x86-64 levels
# Environment: SSDRAG_BUILD_DIR (default build), SSDRAG_JOBS (default: all cores; the main job also runs
# that many DEM runs at a time).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-}
case "$mode" in
  main|test) ;;
  *) echo "usage: bash tools/bootstrap.sh main|test" >&2; exit 2 ;;
esac

# Debian 12 packages only (see README.md "Dependencies").
packages=(g++ gfortran cmake ninja-build pkgconf
          libeigen3-dev libnlopt-cxx-dev libhdf5-dev zlib1g-dev hdf5-tools libtomlplusplus-dev libcli11-dev
          libgtest-dev libgmock-dev libbenchmark-dev
          python3 python3-matplotlib python3-h5py)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "bootstrap: installing ${missing[*]}"
  sudo_cmd=(); [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build=${SSDRAG_BUILD_DIR:-build}
jobs=${SSDRAG_JOBS:-$(nproc)}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$jobs"

if [ "$mode" = main ]; then
  exec bash tools/main_job.sh "$build"
fi
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 600
# ThreadSanitizer on what runs on two threads of its own (the averaging worker, the build ahead and its sharing with
# the engine's thread; 2-thread runs with their checkpoints), in a build of its own: a data race fails the test, also
# in a run the test starts.
tsan=${build%/}-tsan
cmake -S . -B "$tsan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSSDRAG_SANITIZE=thread \
  -DSSDRAG_BUILD_BENCHMARKS=OFF -DSSDRAG_BUILD_CALIBRATE=OFF > /dev/null
cmake --build "$tsan" -j "$jobs" --target test_dem_averaging test_dem_io test_dem_h5 test_dem_cli test_dem_fast \
  test_dem_build_ahead ssdrag-dem
# setarch -R: without address randomisation (GCC 12's TSan aborts on kernels with vm.mmap_rnd_bits > 28).
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" setarch "$(uname -m)" -R \
  ctest --test-dir "$tsan" --output-on-failure -j "$jobs" \
  --timeout 600 --no-tests=error \
  -R '^(AveragingWorker|Averager|BackgroundFiles|H5Chunks|FastPath\.BuildsFoundAhead|BuildAhead\.|Cli\.TwoThreads|Cli\.SigtermOnTwoThreads)'
# The same bits on every instruction set: the DEM's fast path against its reference engine and the stream
# placements' golden hashes in a -march=native build (FMA, AVX-512 here), and the closure's batched kernels
# compiled for baseline x86-64, x86-64-v3 and -v4 against the multiversioned library (x86-64 only).
native=${build%/}-native
cmake -S . -B "$native" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSSDRAG_NATIVE=ON -DSSDRAG_BUILD_BENCHMARKS=OFF \
  -DSSDRAG_BUILD_CALIBRATE=OFF > /dev/null
cmake --build "$native" -j "$jobs" --target test_dem_fast test_dem_case test_closure
native_suites='FastPath|CaseFile|CaseFileErrors|Stream|RelaxedStream|BuildCase'  # the three binaries' suites
native_suites+='|RadialDistribution|Syamlal|CorrectionForms|Corrected|ModelFile|AtomicFile|Coverage'
native_suites+='|CorrectionModelCoverage|CoveredCells|ModelFileCoverage|CApi|FastMath|DefaultModel'
ctest --test-dir "$native" --output-on-failure -j "$jobs" --timeout 600 --no-tests=error -R "^($native_suites)\."
if [ "$(uname -m)" = x86_64 ]; then sh benchmarks/closure/isa_bits.sh "$build"; fi
