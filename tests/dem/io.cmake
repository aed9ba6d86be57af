# DEM I/O tests: case files, stream placement, run files, checkpoints, progress, resume, the ssdrag-dem program.
ssdrag_add_gtest(test_dem_case
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/case/test_case_file.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/case/test_stream.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/case/test_relaxed_stream.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/case/test_build_case.cpp
  LIBS ssdrag::dem)
target_compile_definitions(test_dem_case PRIVATE SSDRAG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

ssdrag_add_gtest(test_dem_io
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/io/test_run_file.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/io/test_checkpoint_progress.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/io/test_resume.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/io/test_background_files.cpp
  LIBS ssdrag::dem)

# The run file's HDF5 layer (dem/src/io/h5.hpp, internal) against HDF5's own filters.
find_package(HDF5 REQUIRED COMPONENTS C)
ssdrag_add_gtest(test_dem_h5
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/io/test_h5_chunks.cpp
  LIBS ssdrag::dem hdf5::hdf5)
target_include_directories(test_dem_h5 PRIVATE ${PROJECT_SOURCE_DIR}/dem/src/io)

if(TARGET ssdrag-dem)
  ssdrag_add_gtest(test_dem_cli
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/io/test_cli.cpp
            ${CMAKE_CURRENT_SOURCE_DIR}/io/test_cli_messages.cpp
    LIBS ssdrag::dem)
  target_compile_definitions(test_dem_cli PRIVATE SSDRAG_DEM_EXE="$<TARGET_FILE:ssdrag-dem>"
                                                 SSDRAG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_dem_cli ssdrag-dem)
endif()

# Every public header of the I/O part compiles on its own (STYLE.md section 6): one translation unit per header.
file(GLOB _ssdrag_dem_io_headers RELATIVE ${PROJECT_SOURCE_DIR}/dem/include
     ${PROJECT_SOURCE_DIR}/dem/include/dem/case/*.hpp ${PROJECT_SOURCE_DIR}/dem/include/dem/io/*.hpp)
set(_ssdrag_dem_io_header_tus "")
foreach(_h IN LISTS _ssdrag_dem_io_headers)
  string(MAKE_C_IDENTIFIER "${_h}" _id)
  set(_tu ${CMAKE_CURRENT_BINARY_DIR}/io_headers/${_id}.cpp)
  file(CONFIGURE OUTPUT ${_tu} CONTENT "#include \"${_h}\"\n#include \"${_h}\"\n")
  list(APPEND _ssdrag_dem_io_header_tus ${_tu})
endforeach()
add_library(test_dem_io_headers OBJECT ${_ssdrag_dem_io_header_tus})
target_link_libraries(test_dem_io_headers PRIVATE ssdrag::dem)
ssdrag_set_warnings(test_dem_io_headers)
