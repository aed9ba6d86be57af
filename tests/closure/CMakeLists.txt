ssdrag_add_gtest(test_closure
  SOURCES test_radial_distribution.cpp test_syamlal.cpp test_correction_forms.cpp test_corrected.cpp
          test_model_file.cpp test_atomic_file.cpp test_coverage.cpp test_c_api.cpp test_fast_math.cpp test_default_model.cpp
          test_dense_model.cpp
  LIBS ssdrag::closure)
target_compile_definitions(test_closure PRIVATE SSDRAG_DEFAULT_MODEL_PATH="${SSDRAG_DEFAULT_MODEL_FILE}"
                                                SSDRAG_DEFAULT_POINTS_PATH="${SSDRAG_DEFAULT_POINTS_FILE}"
                                                SSDRAG_DEFAULT_MODEL_IS_SHIPPED=${SSDRAG_DEFAULT_MODEL_IS_SHIPPED}
                                                SSDRAG_DENSE_MODEL_PATH="${PROJECT_SOURCE_DIR}/data/models/dense.toml"
                                                SSDRAG_DENSE_POINTS_PATH="${PROJECT_SOURCE_DIR}/data/models/dense_points.csv")
# test_fast_math.cpp tests an internal header of the library
target_include_directories(test_closure PRIVATE ${PROJECT_SOURCE_DIR}/closure/src)

# The C API header is plain C: a C program uses it (and runs a smoke check).
add_executable(test_c_header c_api_smoke.c)
target_link_libraries(test_c_header PRIVATE ssdrag::closure)
set_target_properties(test_c_header PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON LINKER_LANGUAGE CXX)
ssdrag_set_warnings(test_c_header)
add_test(NAME closure.c_header_smoke COMMAND test_c_header)

# Every public header compiles on its own.
file(GLOB _public_headers RELATIVE ${PROJECT_SOURCE_DIR}/closure/include ${PROJECT_SOURCE_DIR}/closure/include/ssdrag/*.hpp
     ${PROJECT_SOURCE_DIR}/closure/include/ssdrag/detail/*.hpp)
set(_tus "")
foreach(h IN LISTS _public_headers)
  string(MAKE_C_IDENTIFIER "${h}" id)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/header_${id}.cpp)
  file(WRITE ${tu}.in "#include <${h}>\n#include <${h}>\nint header_${id}_dummy() { return 0; }\n")
  configure_file(${tu}.in ${tu} COPYONLY)
  list(APPEND _tus ${tu})
endforeach()
add_library(test_closure_headers OBJECT ${_tus})
target_link_libraries(test_closure_headers PRIVATE ssdrag::closure)
ssdrag_set_warnings(test_closure_headers)

# The command-line front end, run as a user would.
ssdrag_add_gtest(test_closure_cli SOURCES test_cli.cpp LIBS ssdrag::closure)
target_compile_definitions(test_closure_cli PRIVATE SSDRAG_CLOSURE_CLI="$<TARGET_FILE:ssdrag-closure>"
                                                    SSDRAG_DEFAULT_MODEL_PATH="${SSDRAG_DEFAULT_MODEL_FILE}")
add_dependencies(test_closure_cli ssdrag-closure)

# The batched kernels' helpers are inlined (a call in their loops is a silent 10x slow-down).
add_test(NAME closure.kernels_inlined COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/kernels_inlined.sh $<TARGET_FILE:ssdrag_closure>)
# ... and the check itself finds an out-of-line functor (it must refuse this library, naming the functor)
add_library(kernels_inlined_fixture SHARED kernels_inlined_fixture.cpp)
add_test(NAME closure.kernels_inlined_fixture
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/kernels_inlined.sh $<TARGET_FILE:kernels_inlined_fixture>)
set_tests_properties(closure.kernels_inlined_fixture PROPERTIES
  PASS_REGULAR_EXPRESSION "compiled out of line in .*PlateauOmega<true>::operator\\(\\)")

# The Python interface (closure/python/ssdrag.py) against ssdrag-closure's values, and the ParaView filter
# example under pvbatch (Debian's paraview; skipped without it). Debian's interpreter: numpy.
get_target_property(_ssdrag_closure_type ssdrag_closure TYPE)
if(_ssdrag_closure_type STREQUAL "SHARED_LIBRARY" AND SSDRAG_PLOT_PYTHON3)
  set(_ssdrag_python_env "SSDRAG_LIBRARY=$<TARGET_FILE:ssdrag_closure>;PYTHONPATH=${PROJECT_SOURCE_DIR}/closure/python")
  add_test(NAME closure.python
    COMMAND ${SSDRAG_PLOT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_python.py $<TARGET_FILE:ssdrag-closure>
            ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION})
  set_tests_properties(closure.python PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "${_ssdrag_python_env}")
  add_test(NAME closure.python_install
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_python_install.sh ${CMAKE_COMMAND} ${PROJECT_SOURCE_DIR}
            $<TARGET_FILE:ssdrag_closure> $<TARGET_SONAME_FILE_NAME:ssdrag_closure> ${SSDRAG_PLOT_PYTHON3}
            ${CMAKE_CURRENT_BINARY_DIR}/python_install_work)
  add_test(NAME closure.plot_model
    COMMAND ${SSDRAG_PLOT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_model.py $<TARGET_FILE:ssdrag-closure>
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(closure.plot_model PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "${_ssdrag_python_env}")
  find_program(SSDRAG_PVBATCH pvbatch)
  if(SSDRAG_PVBATCH)
    add_test(NAME closure.paraview_filter
      COMMAND ${SSDRAG_PVBATCH} ${CMAKE_CURRENT_SOURCE_DIR}/test_paraview_filter.py
              ${PROJECT_SOURCE_DIR}/closure/python/examples/paraview_correction_filter.py)
    set_tests_properties(closure.paraview_filter PROPERTIES ENVIRONMENT "${_ssdrag_python_env}" TIMEOUT 120)
  else()
    add_test(NAME closure.paraview_filter COMMAND ${SSDRAG_PLOT_PYTHON3} -c
             "print('SKIPPED: no pvbatch (Debian package paraview): the ParaView filter example was not run'); raise SystemExit(77)")
    set_tests_properties(closure.paraview_filter PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endif()
