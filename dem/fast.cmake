# The fast path of issue 6: free flight done lazily, a stream moving as one block binned once in its own
# frame, contact kernels and integrator shared with the reference engine (bit-identical results).
list(APPEND SSDRAG_DEM_FAST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/fast/fast_simulation.cpp)
