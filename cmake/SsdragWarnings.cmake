# Warnings on, and clean: every ssdrag target calls ssdrag_set_warnings().
function(ssdrag_set_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual>
    $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic>
    $<$<COMPILE_LANGUAGE:Fortran>:-Wall -Wextra -std=f2008 -Wno-compare-reals>)
  if(SSDRAG_NATIVE)
    # GCC 12 reports false -Wmaybe-uninitialized inside its own AVX-512 intrinsics as Eigen uses them.
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-march=native -Wno-maybe-uninitialized>)
  endif()
endfunction()
