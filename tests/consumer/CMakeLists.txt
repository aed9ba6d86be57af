# Installs ssdrag into a scratch prefix, then builds and runs an outside project against it: with
# find_package(ssdrag CONFIG) (C++, C and Fortran) and with pkg-config (C).
add_test(NAME consumer.install_find_package_pkgconfig
  COMMAND ${CMAKE_COMMAND} -E env bash ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.sh
          ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/project ${CMAKE_CURRENT_BINARY_DIR}/work ${CMAKE_COMMAND}
          ${CMAKE_C_COMPILER})
set_tests_properties(consumer.install_find_package_pkgconfig PROPERTIES TIMEOUT 300)
