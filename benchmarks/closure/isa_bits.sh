#!/bin/sh
# Checks that the batched kernels give the same bits at every ISA level: compiles the kernel sources without
# multiversioning for baseline x86-64, x86-64-v3 and x86-64-v4, relinks each with the build's other objects,
# runs isa_bits.cpp against each and against the build's (multiversioned) library, and compares the hashes.
#   sh benchmarks/closure/isa_bits.sh build
set -e
B=$(cd "${1:-build}" && pwd)
S=$(cd "$(dirname "$0")/../.." && pwd)
T=$(mktemp -d)
O=$B/closure/CMakeFiles/ssdrag_closure.dir
KERNELS="syamlal corrected correction_kernels correction_forms"
c++ -O2 -std=c++20 -I$S/closure/include -I$B/closure/include $S/benchmarks/closure/isa_bits.cpp \
  -L$B/closure -lssdrag -o $T/isa_bits
LD_LIBRARY_PATH=$B/closure $T/isa_bits > $T/multiversioned.txt
for isa in default v3 v4; do
  mkdir -p $T/$isa
  case $isa in default) M="" ;; v3) M="-march=x86-64-v3" ;; v4) M="-march=x86-64-v4" ;; esac
  for f in $KERNELS; do
    c++ -I$S/closure/include -I$B/closure/include -I$S/closure/src -O3 -DNDEBUG -fPIC -std=c++20 -fno-trapping-math \
      -fopenmp-simd -ffp-contract=off -DSSDRAG_NO_MULTIVERSION $M -c $S/closure/src/$f.cpp -o $T/$isa/$f.o
  done
  others=$(ls $O/src/*.o | grep -vE '/(syamlal|corrected|correction_kernels|correction_forms)\.cpp\.o$')
  soname=$(basename "$(readlink "$B/closure/libssdrag.so")")
  c++ -shared -Wl,-soname,$soname -o $T/$isa/$soname $T/$isa/*.o $others $O/default_model_text.cpp.o \
    -ltomlplusplus
  LD_LIBRARY_PATH=$T/$isa $T/isa_bits > $T/$isa.txt
done
md5sum $T/multiversioned.txt $T/default.txt $T/v3.txt $T/v4.txt
if cmp -s $T/default.txt $T/v3.txt && cmp -s $T/v3.txt $T/v4.txt && cmp -s $T/v4.txt $T/multiversioned.txt; then
  echo "same bits at every ISA level"; rm -rf $T
else
  echo "DIFFERENT bits (outputs kept in $T)"; exit 1
fi
