# Averaging tests (issue 4). All together well under a minute.
find_package(HDF5 REQUIRED COMPONENTS C)
ssdrag_add_gtest(test_dem_averaging
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/averaging/test_overlap.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/averaging/test_windows.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/averaging/test_run_file.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/averaging/test_stream.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/averaging/test_plot.cpp
  LIBS ssdrag::dem hdf5::hdf5)
