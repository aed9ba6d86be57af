# Run by `cmake --install` (cmake/SsdragInstall.cmake sets SSDRAG_PY_* first): installs ssdrag.py told the
# shared library's path relative to itself, and plot_model.py told the module's directory, so that both work
# from wherever they were installed without PYTHONPATH or LD_LIBRARY_PATH. Install directories relative to the
# prefix are taken against the prefix of this install (cmake --install --prefix), absolute ones as they are.
foreach(dir SSDRAG_PY_MODULE_DIR SSDRAG_PY_LIBRARY_DIR SSDRAG_PY_SCRIPT_DIR)
  if(NOT IS_ABSOLUTE "${${dir}}")
    set(${dir} "${CMAKE_INSTALL_PREFIX}/${${dir}}")
  endif()
endforeach()

# Copies SOURCE_DIR/name with `placeholder` replaced into `dir` (file(INSTALL): DESTDIR, the manifest, the
# "-- Installing:" line). string(REPLACE), not configure_file: the module's decorators are @-words too.
function(ssdrag_install_python name dir placeholder value permissions)
  file(READ "${SSDRAG_PY_SOURCE_DIR}/${name}" text)
  string(REPLACE "${placeholder}" "${value}" text "${text}")
  file(WRITE "${SSDRAG_PY_STAGE_DIR}/${name}" "${text}")
  file(INSTALL "${SSDRAG_PY_STAGE_DIR}/${name}" DESTINATION "${dir}" FILE_PERMISSIONS ${permissions})
endfunction()

set(_read OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)
file(RELATIVE_PATH _to_library "${SSDRAG_PY_MODULE_DIR}" "${SSDRAG_PY_LIBRARY_DIR}/${SSDRAG_PY_SONAME}")
ssdrag_install_python(ssdrag.py "${SSDRAG_PY_MODULE_DIR}" "@SSDRAG_PYTHON_TO_LIBRARY@" "${_to_library}" "${_read}")
file(RELATIVE_PATH _to_module "${SSDRAG_PY_SCRIPT_DIR}" "${SSDRAG_PY_MODULE_DIR}")
ssdrag_install_python(plot_model.py "${SSDRAG_PY_SCRIPT_DIR}" "@SSDRAG_PLOT_TO_MODULE@" "${_to_module}"
                      "${_read};OWNER_EXECUTE;GROUP_EXECUTE;WORLD_EXECUTE")
