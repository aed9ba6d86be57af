# Fast path (issue 6): bit-for-bit agreement with the reference engine, stress cases, brute-force contacts.
ssdrag_add_gtest(test_dem_fast
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fast/test_fast_vs_reference.cpp
  LIBS ssdrag::dem)
target_include_directories(test_dem_fast PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/engine)
target_compile_definitions(test_dem_fast PRIVATE SSDRAG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
