#!/usr/bin/env bash
# run_consumer.sh BUILD_DIR PROJECT_DIR WORK_DIR CMAKE CC
set -euo pipefail
build=$1 project=$2 work=$3 cmake=$4 cc=$5
rm -rf "$work" && mkdir -p "$work"
prefix=$work/prefix
"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log"

# find_package(ssdrag CONFIG REQUIRED) + target_link_libraries(app PRIVATE ssdrag::closure)
"$cmake" -S "$project" -B "$work/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
"$cmake" --build "$work/build" > "$work/build.log"
"$work/build/consumer_cpp"
"$work/build/consumer_c"
"$work/build/consumer_fortran"

# pkg-config --cflags --libs ssdrag
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig:$prefix/lib/x86_64-linux-gnu/pkgconfig"
libdir=$(pkg-config --variable=libdir ssdrag)
"$cc" -std=c99 -Wall -Werror "$project/consumer.c" $(pkg-config --cflags --libs ssdrag) -Wl,-rpath,"$libdir" -lm \
  -o "$work/consumer_pkgconfig"
"$work/consumer_pkgconfig"
# installed programs find the library through their runtime path, without LD_LIBRARY_PATH
env -u LD_LIBRARY_PATH "$prefix/bin/ssdrag-closure" eval --alpha-s 0.16 --alpha-b 0.05 --slip 0.5 --delta 3e-3 > "$work/eval.txt"
grep -q "K_cg" "$work/eval.txt"
echo "consumer: find_package and pkg-config builds ran; installed ssdrag-closure runs"
