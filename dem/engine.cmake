# The DEM engine: particles, contact models, neighbour search, integration, Simulation.
set(SSDRAG_DEM_ENGINE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/simulation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/detail/ordered_worker.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/contact/effective.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/contact/history.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/neighbor/cell_list.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/neighbor/verlet_list.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/integrate/velocity_verlet.cpp)
