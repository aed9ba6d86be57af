# ssdrag::closure - corrected Syamlal solid-solid drag (C++ API, C API, Fortran module).
find_package(tomlplusplus REQUIRED)

# The model files compiled into the library (ssdrag::built_in_model(name)), a name and a file per model, in the
# order the names are listed: the default (replaceable) and the model for dense cells. A model is built in by
# its pair here; built_in_model_texts.cpp.in makes the one table the library reads from these.
set(SSDRAG_DEFAULT_MODEL_FILE "${PROJECT_SOURCE_DIR}/data/models/default.toml" CACHE FILEPATH
    "Correction model built into the closure library")
set(SSDRAG_BUILT_IN_MODELS
    default "${SSDRAG_DEFAULT_MODEL_FILE}"
    dense "${PROJECT_SOURCE_DIR}/data/models/dense.toml")
set(SSDRAG_BUILT_IN_MODEL_TABLE "")
set(SSDRAG_BUILT_IN_MODEL_FILES "")
list(LENGTH SSDRAG_BUILT_IN_MODELS ssdrag_n)
math(EXPR ssdrag_odd "${ssdrag_n} % 2")
if(ssdrag_n EQUAL 0 OR ssdrag_odd)
  message(FATAL_ERROR "SSDRAG_BUILT_IN_MODELS: expected name and file pairs, got ${ssdrag_n} entries")
endif()
# The names (the even entries) become C++ string literals and are looked up by name: each one an identifier
# (nothing to escape) and given once (a second entry of a name was never reached). A file path is no name, so
# default and dense are looked for among the names only.
set(ssdrag_names "")
math(EXPR ssdrag_last "${ssdrag_n} - 2")
foreach(ssdrag_i RANGE 0 ${ssdrag_last} 2)
  list(GET SSDRAG_BUILT_IN_MODELS ${ssdrag_i} ssdrag_name)
  if(NOT ssdrag_name MATCHES "^[a-z][a-z0-9_]*$")
    message(FATAL_ERROR "SSDRAG_BUILT_IN_MODELS: entry ${ssdrag_i} (from 0) \"${ssdrag_name}\" is not a model name "
                        "(expected ^[a-z][a-z0-9_]*$, each name followed by its file)")
  endif()
  if(ssdrag_name IN_LIST ssdrag_names)
    message(FATAL_ERROR "SSDRAG_BUILT_IN_MODELS: entry ${ssdrag_i} (from 0) names the model \"${ssdrag_name}\" a second time")
  endif()
  list(APPEND ssdrag_names "${ssdrag_name}")
endforeach()
# default_model() and dense_model_text() name theirs
foreach(ssdrag_needed default dense)
  if(NOT ssdrag_needed IN_LIST ssdrag_names)
    list(JOIN ssdrag_names ", " ssdrag_listed)
    message(FATAL_ERROR "SSDRAG_BUILT_IN_MODELS: no model named \"${ssdrag_needed}\" (the names: ${ssdrag_listed})")
  endif()
endforeach()
foreach(ssdrag_i RANGE 0 ${ssdrag_last} 2)
  math(EXPR ssdrag_j "${ssdrag_i} + 1")
  list(GET SSDRAG_BUILT_IN_MODELS ${ssdrag_i} ssdrag_name)
  list(GET SSDRAG_BUILT_IN_MODELS ${ssdrag_j} ssdrag_file)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${ssdrag_file}")
  file(READ "${ssdrag_file}" ssdrag_text)
  string(FIND "${ssdrag_text}" ")ssdrag_model\"" ssdrag_delimiter_at)
  if(NOT ssdrag_delimiter_at EQUAL -1)  # it would end the raw string the text is compiled in
    message(FATAL_ERROR "SSDRAG_BUILT_IN_MODELS: ${ssdrag_file} contains ')ssdrag_model\"', which cannot be built in")
  endif()
  string(APPEND SSDRAG_BUILT_IN_MODEL_TABLE "    {\"${ssdrag_name}\", R\"ssdrag_model(${ssdrag_text})ssdrag_model\"},\n")
  string(APPEND SSDRAG_BUILT_IN_MODEL_FILES " ${ssdrag_file}")
endforeach()
configure_file(src/built_in_model_texts.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/built_in_model_texts.cpp @ONLY)
configure_file(include/ssdrag/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/ssdrag/version.hpp @ONLY)

add_library(ssdrag_closure
  src/mixture.cpp
  src/radial_distribution.cpp
  src/syamlal.cpp
  src/correction.cpp
  src/coverage.cpp
  src/correction_forms.cpp
  src/correction_kernels.cpp
  src/correction_registry.cpp
  src/corrected.cpp
  src/model_file.cpp
  src/atomic_file.cpp
  src/c_api.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/built_in_model_texts.cpp)
add_library(ssdrag::closure ALIAS ssdrag_closure)
# Before 1.0 a minor version may change the C++ ABI (0.2.0 did: CorrectionModel gained a coverage), so the
# soname carries major.minor; the C API only grows.
set(SSDRAG_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
set_target_properties(ssdrag_closure PROPERTIES
  OUTPUT_NAME ssdrag EXPORT_NAME closure
  VERSION ${PROJECT_VERSION} SOVERSION ${SSDRAG_SOVERSION})
target_include_directories(ssdrag_closure PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(ssdrag_closure PUBLIC cxx_std_20)
# The C++ runtime a C or Fortran link line lacks (GCC: stdc++ m): what the C++ compiler links beyond the C one.
set(SSDRAG_CXX_RUNTIME_LIBS ${CMAKE_CXX_IMPLICIT_LINK_LIBRARIES})
list(REMOVE_ITEM SSDRAG_CXX_RUNTIME_LIBS ${CMAKE_C_IMPLICIT_LINK_LIBRARIES})
list(REMOVE_DUPLICATES SSDRAG_CXX_RUNTIME_LIBS)
get_target_property(_ssdrag_closure_type ssdrag_closure TYPE)
if(_ssdrag_closure_type STREQUAL "STATIC_LIBRARY")
  # A static libssdrag.a leaves its dependencies to the consumer's link: toml++ (a compiled library;
  # ssdragConfig.cmake finds it again, ssdrag.pc requires it privately) and the C++ runtime (a C-only or
  # Fortran-only program is not linked by the C++ compiler). Exported as $<LINK_ONLY:...>: no usage requirements.
  set(SSDRAG_CLOSURE_STATIC ON)
  target_link_libraries(ssdrag_closure PRIVATE tomlplusplus::tomlplusplus ${SSDRAG_CXX_RUNTIME_LIBS})
else()
  # libssdrag.so links toml++ itself: nothing for its consumers.
  set(SSDRAG_CLOSURE_STATIC OFF)
  target_link_libraries(ssdrag_closure PRIVATE $<BUILD_INTERFACE:tomlplusplus::tomlplusplus>)
endif()
set(SSDRAG_CLOSURE_STATIC ${SSDRAG_CLOSURE_STATIC} PARENT_SCOPE)
set(SSDRAG_CXX_RUNTIME_LIBS ${SSDRAG_CXX_RUNTIME_LIBS} PARENT_SCOPE)
ssdrag_set_warnings(ssdrag_closure)
# No code here relies on floating-point exception flags; without this GCC will not if-convert (and so not
# vectorise) the masked selects of the batched kernels. Results are unchanged: no reassociation is allowed.
# -fopenmp-simd: honour `#pragma omp simd` (reductions over 0/1 flags) without linking an OpenMP runtime.
# -ffp-contract=off: the AVX-512, AVX2 and baseline versions of a kernel give the same bits (no FMA contraction).
target_compile_options(ssdrag_closure PRIVATE -fno-trapping-math -fopenmp-simd -ffp-contract=off)

# Fortran 2008 module `ssdrag` over the C API.
add_library(ssdrag_fortran fortran/ssdrag.f90)
add_library(ssdrag::fortran ALIAS ssdrag_fortran)
set_target_properties(ssdrag_fortran PROPERTIES
  OUTPUT_NAME ssdrag_fortran EXPORT_NAME fortran
  VERSION ${PROJECT_VERSION} SOVERSION ${SSDRAG_SOVERSION}
  Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fortran_modules)
target_include_directories(ssdrag_fortran PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/fortran_modules>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ssdrag/fortran>)
target_link_libraries(ssdrag_fortran PUBLIC ssdrag_closure)
ssdrag_set_warnings(ssdrag_fortran)

# Command-line front end: evaluates the closure (the main job until the DEM and calibration land).
find_package(CLI11 CONFIG REQUIRED)
# What the three command-line programs share (header-only, over CLI11): ssdrag-dem and ssdrag-calibrate link
# it too. Not installed: only executables use it.
add_library(ssdrag_app_support INTERFACE)
target_include_directories(ssdrag_app_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/apps)
target_link_libraries(ssdrag_app_support INTERFACE CLI11::CLI11)
add_executable(ssdrag-closure apps/closure_main.cpp)
target_link_libraries(ssdrag-closure PRIVATE ssdrag::closure ssdrag_app_support)
ssdrag_set_warnings(ssdrag-closure)
