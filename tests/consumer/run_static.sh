#!/usr/bin/env bash
# run_static.sh SOURCE_DIR PROJECT_DIR WORK_DIR CMAKE GENERATOR CC CXX FC [PKG_CONFIG]
# Builds the closure alone (no DEM, calibration, tests or benchmarks) as static libraries (BUILD_SHARED_LIBS=OFF)
# in WORK_DIR/build, then has run_consumer.sh install it and build the outside project against libssdrag.a:
# with find_package (C++, C and Fortran together, C alone, Fortran alone) and with `pkg-config --static`
# (skipped, and says so, when there is no pkg-config). toml++ and the C++ runtime must reach every link line.
set -euo pipefail
src=$1 project=$2 work=$3 cmake=$4 generator=$5 cc=$6 cxx=$7 fc=$8 pkg_config=${9:-}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

rm -rf "$work" && mkdir -p "$work"
SECONDS=0
"$cmake" -S "$src" -B "$work/build" -G "$generator" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=OFF \
  -DSSDRAG_BUILD_DEM=OFF -DSSDRAG_BUILD_CALIBRATE=OFF -DSSDRAG_BUILD_TESTS=OFF -DSSDRAG_BUILD_BENCHMARKS=OFF \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_Fortran_COMPILER="$fc" > "$work/configure.log"
"$cmake" --build "$work/build" --parallel 2 > "$work/build.log"
echo "consumer.static: static closure built in ${SECONDS} s"
[[ -f $work/build/closure/libssdrag.a ]] || { echo "consumer.static: no closure/libssdrag.a in the static build" >&2; exit 1; }

bash "$here/run_consumer.sh" find_package "$work/build" "$project" "$work/find_package" \
  "$cmake" "$cc" "$cxx" "$fc"
rc=0
bash "$here/run_consumer.sh" pkgconfig_static "$work/build" "$project" "$work/pkgconfig" \
  "$cmake" "$cc" "$cxx" "$fc" "$pkg_config" || rc=$?
if [[ $rc == 77 ]]; then
  echo "consumer.static: the find_package builds ran; pkg-config --static was not tested (no pkg-config)"
elif [[ $rc != 0 ]]; then
  exit "$rc"
fi
echo "consumer.static: done in ${SECONDS} s"
