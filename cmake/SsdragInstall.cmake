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

# The Python module (closure/python/ssdrag.py: the C API through ctypes, for post-processing and ParaView)
# where this prefix's interpreter looks (Debian: <prefix>/lib/python3.X/dist-packages, on sys.path for /usr
# and /usr/local), told the shared library's path relative to itself; the ParaView filter example and
# plot_model.py in share/ssdrag/python. A static build has no library for it to load: not installed.
if(NOT SSDRAG_CLOSURE_STATIC)
  find_program(SSDRAG_INSTALL_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  set(_ssdrag_python_dir lib/python3/dist-packages)
  if(SSDRAG_INSTALL_PYTHON3)
    execute_process(COMMAND ${SSDRAG_INSTALL_PYTHON3} -c "import sys; print(f'{sys.version_info[0]}.{sys.version_info[1]}')"
                    OUTPUT_VARIABLE _ssdrag_python_version OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
    if(_rc EQUAL 0 AND _ssdrag_python_version MATCHES "^3\\.[0-9]+$")
      set(_ssdrag_python_dir lib/python${_ssdrag_python_version}/dist-packages)
    endif()
  endif()
  set(SSDRAG_PYTHON_INSTALL_DIR ${_ssdrag_python_dir} CACHE STRING
      "Where ssdrag.py is installed: relative to the prefix, or absolute (a venv's site-packages); put it on PYTHONPATH if the interpreter does not look there")
  # Written at install time (cmake/SsdragInstallPython.cmake), when the prefix is known (cmake --install
  # --prefix): ssdrag.py told the shared library's path relative to itself (its soname: the ABI it was
  # installed with), plot_model.py told the module's directory.
  install(CODE "set(SSDRAG_PY_SOURCE_DIR \"${PROJECT_SOURCE_DIR}/closure/python\")
set(SSDRAG_PY_STAGE_DIR \"${PROJECT_BINARY_DIR}/python_install\")
set(SSDRAG_PY_MODULE_DIR \"${SSDRAG_PYTHON_INSTALL_DIR}\")
set(SSDRAG_PY_LIBRARY_DIR \"${CMAKE_INSTALL_LIBDIR}\")
set(SSDRAG_PY_SCRIPT_DIR \"${CMAKE_INSTALL_DATADIR}/ssdrag/python\")
set(SSDRAG_PY_SONAME \"$<TARGET_SONAME_FILE_NAME:ssdrag_closure>\")")
  install(SCRIPT ${PROJECT_SOURCE_DIR}/cmake/SsdragInstallPython.cmake)
  install(FILES ${PROJECT_SOURCE_DIR}/closure/python/examples/paraview_correction_filter.py
          DESTINATION ${CMAKE_INSTALL_DATADIR}/ssdrag/python)
endif()
