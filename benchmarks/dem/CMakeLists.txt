include(${CMAKE_CURRENT_SOURCE_DIR}/engine.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/fast.cmake OPTIONAL)

# Two threads handing work to each other once: the floor under any per-step split of the engine (issue 6).
find_package(Threads REQUIRED)
add_executable(bench_dem_thread_handoff ${CMAKE_CURRENT_SOURCE_DIR}/bench_thread_handoff.cpp)
target_link_libraries(bench_dem_thread_handoff PRIVATE benchmark::benchmark Threads::Threads)
ssdrag_set_warnings(bench_dem_thread_handoff)

# The averaging's per-sample sum (ControlVolumes::accumulate) on real samples of a case: what a
# `ssdrag-dem run` spends besides the engine (docs/PERFORMANCE.md, "The command-line run").
add_executable(bench_dem_averaging ${CMAKE_CURRENT_SOURCE_DIR}/bench_averaging.cpp)
target_link_libraries(bench_dem_averaging PRIVATE ssdrag::dem benchmark::benchmark)
target_compile_definitions(bench_dem_averaging PRIVATE SSDRAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ssdrag_set_warnings(bench_dem_averaging)
