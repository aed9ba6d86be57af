# DEM I/O tests: case files, stream placement, run files, checkpoints, progress, resume, the ssdrag-dem program.
ssdrag_add_gtest(test_dem_case
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/case/test_case_file.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/case/test_stream.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/case/test_build_case.cpp
  LIBS ssdrag::dem)
target_compile_definitions(test_dem_case PRIVATE SSDRAG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

ssdrag_add_gtest(test_dem_io
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/io/test_run_file.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/io/test_checkpoint_progress.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/io/test_resume.cpp
  LIBS ssdrag::dem)

if(TARGET ssdrag-dem)
  ssdrag_add_gtest(test_dem_cli
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/io/test_cli.cpp
    LIBS ssdrag::dem)
  target_compile_definitions(test_dem_cli PRIVATE SSDRAG_DEM_EXE="$<TARGET_FILE:ssdrag-dem>")
  add_dependencies(test_dem_cli ssdrag-dem)
endif()
