# Installs ssdrag into a scratch prefix, then builds and runs an outside project against it, as a CFD code
# would: with find_package(ssdrag CONFIG) (C++, C and Fortran), and with pkg-config (ssdrag.pc for C and C++,
# ssdrag-fortran.pc for Fortran; skipped, and says so, when there is no pkg-config).
find_program(SSDRAG_PKG_CONFIG NAMES pkg-config pkgconf DOC "pkg-config for the installed-consumer test")
if(NOT SSDRAG_PKG_CONFIG)
  message(STATUS "pkg-config not found (Debian package pkgconf): consumer.pkgconfig will be skipped")
  set(SSDRAG_PKG_CONFIG "")
endif()
foreach(mode IN ITEMS find_package pkgconfig)
  add_test(NAME consumer.${mode}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.sh ${mode}
            ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/project ${CMAKE_CURRENT_BINARY_DIR}/work_${mode}
            ${CMAKE_COMMAND} ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER} ${CMAKE_Fortran_COMPILER} "${SSDRAG_PKG_CONFIG}")
  set_tests_properties(consumer.${mode} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
                                                  RESOURCE_LOCK ssdrag_install)  # one cmake --install at a time
endforeach()

# consumer.static: the closure alone built again as static libraries (BUILD_SHARED_LIBS=OFF) in a scratch tree,
# installed and consumed the same ways (pkg-config --static): libssdrag.a leaves toml++ and the C++ runtime to
# the consumer's link. About 30 s on two idle cores (2 min beside another build).
add_test(NAME consumer.static
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_static.sh
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/project ${CMAKE_CURRENT_BINARY_DIR}/work_static
          ${CMAKE_COMMAND} "${CMAKE_GENERATOR}" ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER} ${CMAKE_Fortran_COMPILER}
          "${SSDRAG_PKG_CONFIG}")
set_tests_properties(consumer.static PROPERTIES TIMEOUT 600 PROCESSORS 2 RESOURCE_LOCK ssdrag_install)
