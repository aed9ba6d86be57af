# ssdrag::dem, I/O part: case files, stream generation, HDF5 run files, checkpoints, progress, the run loop.
# Included by dem/CMakeLists.txt, which builds ssdrag_dem from the engine and I/O sources.
set(SSDRAG_DEM_IO_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/case/case_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/case/stream.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/case/relaxed_stream.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/case/build_case.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/background_files.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/bytes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/checkpoint.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/h5.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/progress.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/run_reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/run_writer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/run_driver.cpp)
# The stream placements promise the same positions on every platform: the library is compiled without FMA
# contraction (dem/CMakeLists.txt; -march=native, or aarch64, would contract a*b+c and move every sphere).
# The version stored in run files (used when closure's ssdrag/version.hpp does not exist).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/io/run_driver.cpp
  PROPERTIES COMPILE_DEFINITIONS "SSDRAG_DEM_VERSION=\"${PROJECT_VERSION}\"")
