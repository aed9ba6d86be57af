# Fast path (issue 6): bit-for-bit agreement with the reference engine, stress cases, brute-force contacts.
ssdrag_add_gtest(test_dem_fast
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fast/test_fast_vs_reference.cpp
  LIBS ssdrag::dem)
target_include_directories(test_dem_fast PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/engine)
target_compile_definitions(test_dem_fast PRIVATE SSDRAG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Two-thread tests on a shared machine: passive OpenMP waits keep them fast (results do not depend on it).
set(_ssdrag_dem_fast_env_file ${CMAKE_CURRENT_BINARY_DIR}/dem_fast_test_env.cmake)
file(WRITE ${_ssdrag_dem_fast_env_file}
  "set_tests_properties(FastPath.TwoThreadsSameAsOne FastPath.TwoThreadsLargeActiveSetMatchesReference PROPERTIES ENVIRONMENT_MODIFICATION \"OMP_WAIT_POLICY=set:PASSIVE\")\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_ssdrag_dem_fast_env_file})
# Exact free flight (detail::repeated_add, the catch-up's repeated_add_lanes) against the plain loop of additions.
ssdrag_add_gtest(test_dem_free_flight
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fast/test_free_flight.cpp
  LIBS ssdrag::dem)
target_include_directories(test_dem_free_flight PRIVATE ${PROJECT_SOURCE_DIR}/dem/src/fast)
# The build ahead shared between its helper thread and the engine's (dem/src/fast/build_ahead.hpp).
ssdrag_add_gtest(test_dem_build_ahead
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fast/test_build_ahead.cpp
  LIBS ssdrag::dem)
target_include_directories(test_dem_build_ahead PRIVATE ${PROJECT_SOURCE_DIR}/dem/src/fast)
# The epoch build's batched kernels against the scalar expressions they replace (dem/src/fast/build_kernels.hpp).
ssdrag_add_gtest(test_dem_build_kernels
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fast/test_build_kernels.cpp
  LIBS ssdrag::dem)
target_include_directories(test_dem_build_kernels PRIVATE ${PROJECT_SOURCE_DIR}/dem/src/fast)
