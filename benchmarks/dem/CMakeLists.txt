include(${CMAKE_CURRENT_SOURCE_DIR}/engine.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/fast.cmake OPTIONAL)
