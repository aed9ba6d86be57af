# DEM tests, by part (see dem/CMakeLists.txt): engine.cmake (contact, neighbour, integrate, invariants)
# io.cmake (case files, run files, checkpoints, command line) and averaging.cmake (issue 4).
include(${CMAKE_CURRENT_SOURCE_DIR}/engine.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/io.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/averaging.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/fast.cmake OPTIONAL)
