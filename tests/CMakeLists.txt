find_package(GTest REQUIRED)
include(GoogleTest)

# ssdrag_add_gtest(NAME SOURCES... [LIBS libs...]): one GoogleTest executable registered with CTest.
function(ssdrag_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  ssdrag_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "SSDRAG_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# The built-in default model's DEM points sit next to it (default.toml -> default_points.csv). The tests of
# the shipped default (its points, trends, provenance) apply only when it is the one built in.
string(REGEX REPLACE "\\.toml$" "_points.csv" SSDRAG_DEFAULT_POINTS_FILE "${SSDRAG_DEFAULT_MODEL_FILE}")
get_filename_component(_ssdrag_model_real "${SSDRAG_DEFAULT_MODEL_FILE}" REALPATH)
get_filename_component(_ssdrag_shipped_real "${PROJECT_SOURCE_DIR}/data/models/default.toml" REALPATH)
if(_ssdrag_model_real STREQUAL _ssdrag_shipped_real)
  set(SSDRAG_DEFAULT_MODEL_IS_SHIPPED 1)
else()
  set(SSDRAG_DEFAULT_MODEL_IS_SHIPPED 0)
endif()

# The project's Python tools (standard library only).
find_program(SSDRAG_PYTHON3 python3)
if(SSDRAG_PYTHON3)
  add_test(NAME tools.make_campaign COMMAND ${SSDRAG_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_make_campaign.py)
  add_test(NAME tools.default_model COMMAND ${SSDRAG_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_default_model.py)
  add_test(NAME tools.order_runs COMMAND ${SSDRAG_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_order_runs.py)
  if(TARGET ssdrag-dem AND TARGET ssdrag-calibrate)
    add_test(NAME tools.combined_fit
      COMMAND ${SSDRAG_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_combined_fit.py ${PROJECT_BINARY_DIR})
    set_tests_properties(tools.combined_fit PROPERTIES TIMEOUT 300 PROCESSORS 2)
  endif()
  # README.md's C example, compiled and run against the closure as built (linked as a shared library: a
  # static one needs toml++ and the C++ runtime too, which consumer.static checks), and closure/README.md's
  # model-file example, loaded
  get_target_property(_ssdrag_closure_type ssdrag_closure TYPE)
  if(_ssdrag_closure_type STREQUAL "SHARED_LIBRARY")
    set(_ssdrag_fortran_example_args "")
    if(TARGET ssdrag_fortran)
      set(_ssdrag_fortran_example_args --fc ${CMAKE_Fortran_COMPILER}
          --fortran-modules ${PROJECT_BINARY_DIR}/closure/fortran_modules
          --fortran-libdir $<TARGET_FILE_DIR:ssdrag_fortran>)
    endif()
    add_test(NAME docs.readme_examples
      COMMAND ${SSDRAG_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_readme_examples.py
              --cc ${CMAKE_C_COMPILER} --closure-cli $<TARGET_FILE:ssdrag-closure>
              --include ${PROJECT_SOURCE_DIR}/closure/include --include ${PROJECT_BINARY_DIR}/closure/include
              --libdir $<TARGET_FILE_DIR:ssdrag_closure> ${_ssdrag_fortran_example_args})
  endif()
  # Needs h5py and matplotlib (Debian's python3-h5py, python3-matplotlib): skipped without them. Debian's own
  # interpreter first, as tools/main_job.sh draws its figures with it (a python3 earlier on PATH may lack them).
  find_program(SSDRAG_PLOT_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT SSDRAG_PLOT_PYTHON3)
    set(SSDRAG_PLOT_PYTHON3 ${SSDRAG_PYTHON3})
  endif()
  add_test(NAME tools.plot_run COMMAND ${SSDRAG_PLOT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_plot_run.py)
  set_tests_properties(tools.plot_run PROPERTIES SKIP_RETURN_CODE 77)
endif()

add_subdirectory(closure)
add_subdirectory(fortran)
add_subdirectory(consumer)
if(TARGET ssdrag_dem AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/dem/CMakeLists.txt")
  add_subdirectory(dem)
endif()
if(TARGET ssdrag_calibrate AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/calibrate/CMakeLists.txt")
  add_subdirectory(calibrate)
endif()
