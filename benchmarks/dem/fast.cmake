# Fast path (issue 6): a case-file driver for tools/bench_dem_vs_liggghts.sh, and Google Benchmark
# micro-benchmarks of the fast engine on the stream block of bench_engine.cpp.
add_executable(bench_dem_fast_case ${CMAKE_CURRENT_SOURCE_DIR}/bench_fast_case.cpp)
target_link_libraries(bench_dem_fast_case PRIVATE ssdrag::dem)
ssdrag_set_warnings(bench_dem_fast_case)
