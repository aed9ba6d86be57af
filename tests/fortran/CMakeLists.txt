# Fortran: a program that uses module `ssdrag` the way an MFiX-style code would, and prints its results
# with 17 significant digits; a GoogleTest runs it and checks them bit for bit against the C++ API.
add_executable(fortran_driver fortran_driver.f90)
target_link_libraries(fortran_driver PRIVATE ssdrag::fortran)
ssdrag_set_warnings(fortran_driver)

ssdrag_add_gtest(test_fortran SOURCES test_fortran_matches_cpp.cpp LIBS ssdrag::closure)
target_compile_definitions(test_fortran PRIVATE SSDRAG_FORTRAN_DRIVER="$<TARGET_FILE:fortran_driver>")
add_dependencies(test_fortran fortran_driver)
# hand_made_coverage.hpp: the [coverage] table the driver's checks are written for, shared with the C API tests
target_include_directories(test_fortran PRIVATE ${PROJECT_SOURCE_DIR}/tests/closure)
