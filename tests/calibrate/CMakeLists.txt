# Tests of ssdrag::calibrate (issue 5). Run files are written under the test's working directory.
find_package(HDF5 REQUIRED COMPONENTS C)
ssdrag_add_gtest(test_calibrate
  SOURCES test_hash.cpp test_run_file.cpp test_dataset.cpp test_fit.cpp test_calibration.cpp
  LIBS ssdrag::calibrate hdf5::hdf5)
target_compile_definitions(test_calibrate PRIVATE
  SSDRAG_CALIBRATE_EXE="$<TARGET_FILE:ssdrag-calibrate>")
add_dependencies(test_calibrate ssdrag-calibrate)
