# ssdrag::calibrate - fit the correction factor omega(Delta*, r, alpha_s) to DEM run files (issue 5).
find_package(NLopt CONFIG REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Eigen3 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus REQUIRED)

# Debian ships two NLoptConfig.cmake (cmake/nlopt -> NLopt::nlopt, cmake/nlopt_cxx -> NLopt::nlopt_cxx);
# either provides the C API used here.
if(TARGET NLopt::nlopt)
  set(SSDRAG_NLOPT_TARGET NLopt::nlopt)
elseif(TARGET NLopt::nlopt_cxx)
  set(SSDRAG_NLOPT_TARGET NLopt::nlopt_cxx)
else()
  message(FATAL_ERROR "NLopt found but neither NLopt::nlopt nor NLopt::nlopt_cxx is defined")
endif()

add_library(ssdrag_calibrate STATIC
  src/hash.cpp
  src/run_file.cpp
  src/dataset.cpp
  src/fit.cpp
  src/nested_forms.cpp
  src/bootstrap.cpp
  src/selection.cpp
  src/synthetic.cpp
  src/fit_spec.cpp
  src/calibration.cpp
  src/report.cpp
  src/output.cpp)
add_library(ssdrag::calibrate ALIAS ssdrag_calibrate)
target_include_directories(ssdrag_calibrate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssdrag_calibrate
  PUBLIC ssdrag::closure
  PRIVATE ${SSDRAG_NLOPT_TARGET} hdf5::hdf5 Eigen3::Eigen tomlplusplus::tomlplusplus)
target_compile_definitions(ssdrag_calibrate PRIVATE
  SSDRAG_CALIBRATE_VERSION="${PROJECT_VERSION}"
  SSDRAG_REPORT_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/report/plot_report.py"
  SSDRAG_REPORT_SCRIPT_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/ssdrag/plot_report.py")
ssdrag_set_warnings(ssdrag_calibrate)

add_executable(ssdrag-calibrate src/apps/calibrate.cpp)
target_link_libraries(ssdrag-calibrate PRIVATE ssdrag::calibrate ssdrag_app_support)
ssdrag_set_warnings(ssdrag-calibrate)

install(TARGETS ssdrag-calibrate)
install(FILES report/plot_report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/ssdrag)
