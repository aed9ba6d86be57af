# Install rules: libraries, headers, Fortran module, CMake package (find_package(ssdrag CONFIG)), ssdrag.pc and
# ssdrag-fortran.pc.
include(CMakePackageConfigHelpers)

install(TARGETS ssdrag_closure ssdrag_fortran EXPORT ssdragTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})  # include directories: the targets' $<INSTALL_INTERFACE:...>
install(TARGETS ssdrag-closure RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/closure/include/ssdrag DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/closure/include/ssdrag/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ssdrag)
install(DIRECTORY ${PROJECT_BINARY_DIR}/closure/fortran_modules/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ssdrag/fortran
        FILES_MATCHING PATTERN "*.mod")
# the built-in default (for reference) and the shipped model for dense cells (to load: data/models/README.md)
install(FILES ${PROJECT_SOURCE_DIR}/data/models/default.toml ${PROJECT_SOURCE_DIR}/data/models/dense.toml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/ssdrag/models)

set(SSDRAG_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ssdrag)
install(EXPORT ssdragTargets NAMESPACE ssdrag:: DESTINATION ${SSDRAG_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ssdragConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ssdragConfig.cmake INSTALL_DESTINATION ${SSDRAG_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ssdragConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ssdragConfig.cmake ${PROJECT_BINARY_DIR}/ssdragConfigVersion.cmake
        DESTINATION ${SSDRAG_CMAKE_DIR})

# Relocatable: the prefix is found from the .pc file's own location, so `cmake --install --prefix X` works.
file(RELATIVE_PATH SSDRAG_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" SSDRAG_PC_TO_PREFIX "${SSDRAG_PC_TO_PREFIX}")
# ssdrag.pc: C and C++ (the C++ headers need -std=c++20, which a .pc shared with C cannot add);
# ssdrag-fortran.pc: the Fortran library and the module directory (gfortran finds .mod files through -I).
# A static libssdrag.a needs toml++ and the C++ runtime after it (pkg-config --static); a shared one neither.
list(TRANSFORM SSDRAG_CXX_RUNTIME_LIBS PREPEND "-l" REGEX "^[^-/]" OUTPUT_VARIABLE _ssdrag_pc_runtime)
list(JOIN _ssdrag_pc_runtime " " SSDRAG_PC_LIBS_PRIVATE)
if(SSDRAG_CLOSURE_STATIC)
  set(SSDRAG_PC_REQUIRES_PRIVATE "Requires.private: tomlplusplus")
else()
  set(SSDRAG_PC_REQUIRES_PRIVATE "# Requires.private: none (libssdrag.so links toml++ itself)")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/ssdrag.pc.in ${PROJECT_BINARY_DIR}/ssdrag.pc @ONLY)
configure_file(${PROJECT_SOURCE_DIR}/cmake/ssdrag-fortran.pc.in ${PROJECT_BINARY_DIR}/ssdrag-fortran.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/ssdrag.pc ${PROJECT_BINARY_DIR}/ssdrag-fortran.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
