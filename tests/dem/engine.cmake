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

# Every public engine header compiles on its own: one generated translation unit per header, built with the
# suite (a compile failure fails the build).
set(_ssdrag_dem_engine_headers
  particles.hpp simulation.hpp setup.hpp vec3.hpp
  contact/geometry.hpp contact/normal_hertz.hpp contact/damping_restitution.hpp contact/tangential_mindlin.hpp
  contact/effective.hpp contact/history.hpp contact/contact_model.hpp
  neighbor/cell_list.hpp neighbor/verlet_list.hpp integrate/velocity_verlet.hpp
  detail/parallel.hpp detail/validate.hpp)
set(_ssdrag_dem_header_tus "")
foreach(_h IN LISTS _ssdrag_dem_engine_headers)
  string(MAKE_C_IDENTIFIER "${_h}" _id)
  set(_tu ${CMAKE_CURRENT_BINARY_DIR}/engine_headers/header_${_id}.cpp)
  if(NOT EXISTS ${_tu})
    file(WRITE ${_tu} "#include \"dem/${_h}\"\n#include \"dem/${_h}\"  // include guard\n")
  endif()
  list(APPEND _ssdrag_dem_header_tus ${_tu})
endforeach()
add_library(test_dem_engine_headers OBJECT ${_ssdrag_dem_header_tus})
target_link_libraries(test_dem_engine_headers PRIVATE ssdrag::dem)
ssdrag_set_warnings(test_dem_engine_headers)

# The two-thread tests: on a shared, oversubscribed machine (parallel builds, ctest -j) OpenMP threads that
# spin at barriers make them ~10x slower; a passive wait policy keeps the test time bounded. Results do not
# depend on it. Applied after GoogleTest discovery has added the tests.
set(_ssdrag_dem_mt_tests
  Determinism.OneAndTwoThreadsBitIdentical Determinism.ResumeFromStateIsBitIdentical
  Determinism.ResumeWithAnotherThreadCountIsBitIdentical
  EngineNeighbours.ContactsEqualBruteForceEveryStep VerletList.BuildEqualsBruteForceWithinSkinIncludingBigParticles
  VerletList.NeverMissesAContactBetweenRebuilds Invariants.ImpulseOnFixedEqualsMomentumLostBySmallParticles)
set(_ssdrag_dem_env_file ${CMAKE_CURRENT_BINARY_DIR}/dem_engine_test_env.cmake)
list(JOIN _ssdrag_dem_mt_tests " " _ssdrag_dem_mt_names)
file(WRITE ${_ssdrag_dem_env_file}
  "set_tests_properties(${_ssdrag_dem_mt_names} PROPERTIES ENVIRONMENT_MODIFICATION \"OMP_WAIT_POLICY=set:PASSIVE\")\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_ssdrag_dem_env_file})
