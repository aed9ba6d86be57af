# ssdrag::dem - the internal DEM. Sources are listed by part, each part in its own file:
#   engine.cmake  particles, contact models, neighbour search, integration, Simulation   -> SSDRAG_DEM_ENGINE_SOURCES
#   io.cmake      case files, stream generation, HDF5 run files, checkpoints, progress   -> SSDRAG_DEM_IO_SOURCES
#   averaging.cmake  control volumes, time windows, DEM vs Syamlal, omega per window -> SSDRAG_DEM_AVERAGING_SOURCES
#   fast.cmake    the fast path of issue 6 (free flight, block-moving stream) -> SSDRAG_DEM_FAST_SOURCES
#   apps.cmake    the ssdrag-dem command-line program
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)  # the averaging worker (std::thread)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)  # run files: the chunks deflated on several threads (io/h5.cpp write_chunks)
find_package(tomlplusplus REQUIRED)

set(SSDRAG_DEM_ENGINE_SOURCES "")
set(SSDRAG_DEM_IO_SOURCES "")
set(SSDRAG_DEM_AVERAGING_SOURCES "")
set(SSDRAG_DEM_FAST_SOURCES "")
include(${CMAKE_CURRENT_SOURCE_DIR}/engine.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/io.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/averaging.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/fast.cmake OPTIONAL)

add_library(ssdrag_dem STATIC ${SSDRAG_DEM_ENGINE_SOURCES} ${SSDRAG_DEM_IO_SOURCES} ${SSDRAG_DEM_AVERAGING_SOURCES}
            ${SSDRAG_DEM_FAST_SOURCES})
add_library(ssdrag::dem ALIAS ssdrag_dem)
target_include_directories(ssdrag_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssdrag_dem PUBLIC ssdrag::closure OpenMP::OpenMP_CXX Threads::Threads
                      PRIVATE tomlplusplus::tomlplusplus hdf5::hdf5 ZLIB::ZLIB)
ssdrag_set_warnings(ssdrag_dem)
# No FMA contraction anywhere in the DEM (and in what includes its headers: the tests, the program): the fast
# path must do the reference engine's roundings bit for bit, and a seed must place the same stream, whatever
# the instruction set (-march=native or a target_clones version with FMA would otherwise contract some
# products into FMAs and not others). The default baseline x86-64 build has no FMA, so this costs it nothing.
target_compile_options(ssdrag_dem PUBLIC $<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)

include(${CMAKE_CURRENT_SOURCE_DIR}/apps.cmake OPTIONAL)
