add_executable(bench_calibrate bench_fit.cpp)
target_link_libraries(bench_calibrate PRIVATE ssdrag::calibrate benchmark::benchmark)
ssdrag_set_warnings(bench_calibrate)
