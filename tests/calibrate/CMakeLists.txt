# Tests of ssdrag::calibrate (issue 5). Run files are written under the test's working directory.
find_package(HDF5 REQUIRED COMPONENTS C)
ssdrag_add_gtest(test_calibrate
  SOURCES test_hash.cpp test_run_file.cpp test_dataset.cpp test_fit.cpp test_nested_forms.cpp test_calibration.cpp
          test_default_model_provenance.cpp test_cli.cpp test_output.cpp
  LIBS ssdrag::calibrate hdf5::hdf5)
target_compile_definitions(test_calibrate PRIVATE
  SSDRAG_CALIBRATE_EXE="$<TARGET_FILE:ssdrag-calibrate>"
  SSDRAG_DEFAULT_POINTS_PATH="${SSDRAG_DEFAULT_POINTS_FILE}"
  SSDRAG_DEFAULT_MODEL_IS_SHIPPED=${SSDRAG_DEFAULT_MODEL_IS_SHIPPED})
# default_points.hpp: the default model's points, shared with the closure's tests
target_include_directories(test_calibrate PRIVATE ${PROJECT_SOURCE_DIR}/tests/closure)
add_dependencies(test_calibrate ssdrag-calibrate)
