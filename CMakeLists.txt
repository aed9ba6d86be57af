cmake_minimum_required(VERSION 3.25)
project(ssdrag
  VERSION 0.2.0
  DESCRIPTION "Coarse-grid corrected solid-solid drag (Syamlal) for Euler-Euler solvers, with the DEM and calibration behind it"
  LANGUAGES C CXX Fortran)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
option(BUILD_SHARED_LIBS "Build ssdrag libraries as shared objects" ON)
option(SSDRAG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SSDRAG_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SSDRAG_BUILD_DEM "Build the internal DEM (needs HDF5)" ON)
option(SSDRAG_BUILD_CALIBRATE "Build the calibration tool (needs NLopt, HDF5)" ON)
option(SSDRAG_NATIVE "Compile for the build machine's CPU (-march=native); off for portable binaries" OFF)
set(SSDRAG_SANITIZE "" CACHE STRING
    "Instrument everything with these GCC sanitizers for checking (e.g. thread; address,undefined); not for use")
if(SSDRAG_SANITIZE)
  add_compile_options(-fsanitize=${SSDRAG_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SSDRAG_SANITIZE})
  # One version of each multiversioned kernel: the ifunc resolvers would run before the sanitizer's runtime.
  add_compile_definitions(SSDRAG_NO_MULTIVERSION)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(SsdragWarnings)

# Installed programs and libraries find libssdrag relative to themselves, wherever the prefix is.
if(NOT DEFINED CMAKE_INSTALL_RPATH)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN")
endif()

add_subdirectory(closure)
if(SSDRAG_BUILD_DEM AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/dem/CMakeLists.txt")
  add_subdirectory(dem)
endif()
if(SSDRAG_BUILD_CALIBRATE AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/calibrate/CMakeLists.txt")
  add_subdirectory(calibrate)
endif()

if(SSDRAG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SSDRAG_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

include(SsdragInstall)
