# DEM engine micro-benchmarks (reference path): ns per particle-step of a stream block passing a big sphere.
add_executable(bench_dem_engine ${CMAKE_CURRENT_SOURCE_DIR}/bench_engine.cpp)
target_link_libraries(bench_dem_engine PRIVATE ssdrag::dem benchmark::benchmark)
ssdrag_set_warnings(bench_dem_engine)
