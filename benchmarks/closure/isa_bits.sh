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
# The levels this CPU can run (glibc's loader knows: "x86-64-v4 (supported, searched)"); a level it cannot run
# is skipped and said so, not failed.
levels=default
for v in v3 v4; do
  if /lib64/ld-linux-x86-64.so.2 --help 2>/dev/null | grep -q "x86-64-$v (supported"; then
    levels="$levels $v"
  else
    echo "isa_bits: this CPU cannot run x86-64-$v: not compared"
  fi
done
for isa in $levels; do
  mkdir -p $T/$isa
  case $isa in default) M="" ;; v3) M="-march=x86-64-v3" ;; v4) M="-march=x86-64-v4" ;; esac
  for f in $KERNELS; do
    c++ -I$S/closure/include -I$B/closure/include -I$S/closure/src -O3 -DNDEBUG -fPIC -std=c++20 -fno-trapping-math \
      -fopenmp-simd -ffp-contract=off -DSSDRAG_NO_MULTIVERSION $M -c $S/closure/src/$f.cpp -o $T/$isa/$f.o
  done
  others=$(ls $O/src/*.o | grep -vE '/(syamlal|corrected|correction_kernels|correction_forms)\.cpp\.o$')
  soname=$(basename "$(readlink "$B/closure/libssdrag.so")")
  c++ -shared -Wl,-soname,$soname -o $T/$isa/$soname $T/$isa/*.o $others $O/built_in_model_texts.cpp.o \
    -ltomlplusplus
  LD_LIBRARY_PATH=$T/$isa $T/isa_bits > $T/$isa.txt
done
same=yes
for isa in $levels; do
  md5sum $T/$isa.txt
  cmp -s $T/$isa.txt $T/multiversioned.txt || same=no
done
md5sum $T/multiversioned.txt
if [ $same = yes ]; then
  echo "same bits at every ISA level ($levels, multiversioned)"; rm -rf $T
else
  echo "DIFFERENT bits (outputs kept in $T)"; exit 1
fi
