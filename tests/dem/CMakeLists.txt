# DEM tests, by part (see dem/CMakeLists.txt): engine.cmake (contact, neighbour, integrate, invariants)
# and io.cmake (case files, run files, checkpoints, command line).
include(${CMAKE_CURRENT_SOURCE_DIR}/engine.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/io.cmake OPTIONAL)
