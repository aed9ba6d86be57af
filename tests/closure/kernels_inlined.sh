#!/bin/sh
# The batched kernels vectorise, at each multiversioned entry point's ISA level, only when their per-block and
# per-cell helpers are inlined into the loops: one left as a call (fast_exp, g0_kernel, a form's functor, a
# block helper) makes ssdrag_corrected_n up to ~10x slower with the same results, so no results test notices.
# The helpers are always_inline; this checks the library has no copy of them.
#   sh tests/closure/kernels_inlined.sh path/to/libssdrag.so
set -e
lib=$1
helpers='ssdrag::detail::(fast_exp|fast_log|g0_kernel|cell_ok|first_bad_cell|syamlal_block|syamlal_block_checked|corrected_block)\b'
functors='ssdrag::detail::[A-Za-z_]*Omega(<[^>]*>)?::operator\(\)'
symbols=$(nm -C --defined-only "$lib") || { echo "kernels_inlined.sh: nm could not read $lib" >&2; exit 2; }
out_of_line=$(printf '%s\n' "$symbols" | grep -E "$helpers|$functors" || true)
if [ -n "$out_of_line" ]; then
  echo "kernel helpers compiled out of line in $lib (a call in a vectorised loop):"
  echo "$out_of_line"
  exit 1
fi
echo "kernel helpers inlined everywhere in $lib"
