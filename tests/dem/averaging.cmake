# Averaging tests (issue 4). All together well under a minute.
find_package(HDF5 REQUIRED COMPONENTS C)

# Every public header of the averaging compiles on its own (one translation unit each).
set(_avg_header_tus "")
foreach(_h overlap options control_volumes windows averager averaging_worker run_file)
  set(_tu ${CMAKE_CURRENT_BINARY_DIR}/averaging_headers/header_${_h}.cpp)
  file(CONFIGURE OUTPUT ${_tu} CONTENT "#include \"dem/averaging/${_h}.hpp\"\n#include \"dem/averaging/${_h}.hpp\"\n")
  list(APPEND _avg_header_tus ${_tu})
endforeach()
add_library(test_dem_averaging_headers OBJECT ${_avg_header_tus})
target_link_libraries(test_dem_averaging_headers PRIVATE ssdrag::dem)
ssdrag_set_warnings(test_dem_averaging_headers)

ssdrag_add_gtest(test_dem_averaging
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/averaging/test_overlap.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/averaging/test_windows.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/averaging/test_averaging_worker.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/averaging/test_run_file.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/averaging/test_stream.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/averaging/test_plot.cpp
  LIBS ssdrag::dem hdf5::hdf5)
add_dependencies(test_dem_averaging test_dem_averaging_headers)
