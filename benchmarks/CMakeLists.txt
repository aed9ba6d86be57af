find_package(benchmark REQUIRED)

add_executable(bench_closure closure/bench_corrected.cpp)
target_link_libraries(bench_closure PRIVATE ssdrag::closure benchmark::benchmark)
ssdrag_set_warnings(bench_closure)

if(TARGET ssdrag_dem AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/dem/CMakeLists.txt")
  add_subdirectory(dem)
endif()
if(TARGET ssdrag_calibrate AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/calibrate/CMakeLists.txt")
  add_subdirectory(calibrate)
endif()
