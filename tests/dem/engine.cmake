# DEM engine tests: contact physics (Chung & Ooi), neighbour search, integration invariants, engine API.
ssdrag_add_gtest(test_dem_contact
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/contact/test_contact_models.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/contact/test_chung_ooi.cpp
  LIBS ssdrag::dem)
ssdrag_add_gtest(test_dem_neighbor
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/neighbor/test_neighbor.cpp
  LIBS ssdrag::dem)
ssdrag_add_gtest(test_dem_integrate
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/integrate/test_invariants.cpp
  LIBS ssdrag::dem)
ssdrag_add_gtest(test_dem_engine
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/engine/test_setup_validation.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/engine/test_determinism.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/engine/test_headers.cpp
  LIBS ssdrag::dem)
