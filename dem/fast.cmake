# The fast path of issue 6: free flight done lazily, a stream moving as one block binned once in its own
# frame, contact kernels and integrator shared with the reference engine (bit-identical results).
list(APPEND SSDRAG_DEM_FAST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/fast_simulation.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/active_kernels.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/free_flight_catch_up.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/later_sampler.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/small_grid.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/build_ahead.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/build_kernels.cpp)
# The per-step kernels are compiled for AVX-512, AVX2 and baseline (target_clones); without FMA contraction
# (the whole library: dem/CMakeLists.txt) all three do the reference engine's roundings.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/fast/active_kernels.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/fast_simulation.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/free_flight_catch_up.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/later_sampler.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/small_grid.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/build_ahead.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/build_kernels.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
