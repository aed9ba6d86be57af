# DEM engine micro-benchmarks (reference path): ns per particle-step of a stream block passing a big sphere.
add_executable(bench_dem_engine ${CMAKE_CURRENT_SOURCE_DIR}/bench_engine.cpp)
target_link_libraries(bench_dem_engine PRIVATE ssdrag::dem benchmark::benchmark)
ssdrag_set_warnings(bench_dem_engine)

# A paper-like stream run reporting the steady drag as a fraction of the momentum flux (compare with
# LIGGGHTS' ~0.55 in ../shared/reference/liggghts-notes.md). Minutes, not a CI test.
add_executable(bench_dem_stream_drag ${CMAKE_CURRENT_SOURCE_DIR}/stream_drag.cpp)
target_link_libraries(bench_dem_stream_drag PRIVATE ssdrag::dem)
ssdrag_set_warnings(bench_dem_stream_drag)
