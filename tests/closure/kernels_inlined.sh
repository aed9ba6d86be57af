#!/bin/sh
# The batched kernels vectorise only when their per-cell helpers are inlined into the loops: one helper left as
# a call (fast_exp, g0_kernel, a form's functor) makes ssdrag_corrected_n ~10x slower with the same results, so
# no results test notices. The helpers are always_inline; this checks the library has no copy of them.
#   sh tests/closure/kernels_inlined.sh path/to/libssdrag.so
set -e
lib=$1
out_of_line=$(nm -C --defined-only "$lib" | grep -E 'ssdrag::detail::(fast_exp|fast_log|g0_kernel)|Omega::operator\(\)' || true)
if [ -n "$out_of_line" ]; then
  echo "kernel helpers compiled out of line in $lib (a call in a vectorised loop):"
  echo "$out_of_line"
  exit 1
fi
echo "kernel helpers inlined everywhere in $lib"
