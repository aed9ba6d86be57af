include(${CMAKE_CURRENT_SOURCE_DIR}/engine.cmake OPTIONAL)
