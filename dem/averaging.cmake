# ssdrag::dem, averaging part (issue 4): sphere-box overlap, control volumes, windows, omega, run-file output.
# Included by dem/CMakeLists.txt into the static library ssdrag_dem.
set(SSDRAG_DEM_AVERAGING_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/averaging/overlap.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/averaging/options.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/averaging/control_volumes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/averaging/windows.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/averaging/averager.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/averaging/averaging_worker.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/averaging/run_file.cpp)
