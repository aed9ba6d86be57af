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

# A code built with -fdefault-integer-8: the module's arguments are integer(c_int) and logical(ssdrag_lk)
# whatever the flags, so the program's status variables, counts and flags declared so fit them. Twice: with the
# module compiled with the flag too (its own copy and module directory: before, its arguments were default
# integers and logicals, 8 bytes there), and against the module as built with default flags, as a solver that
# sets the flag for itself uses the installed one.
add_executable(fortran_int8 fortran_int8.f90 ${PROJECT_SOURCE_DIR}/closure/fortran/ssdrag.f90)
set_target_properties(fortran_int8 PROPERTIES Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fortran_int8_modules)
target_compile_options(fortran_int8 PRIVATE -fdefault-integer-8)
target_link_libraries(fortran_int8 PRIVATE ssdrag::closure)
ssdrag_set_warnings(fortran_int8)
add_test(NAME fortran.default_integer_8 COMMAND fortran_int8)
add_executable(fortran_int8_built_module fortran_int8.f90)
set_target_properties(fortran_int8_built_module PROPERTIES
                      Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fortran_int8_built_module_modules)
target_compile_options(fortran_int8_built_module PRIVATE -fdefault-integer-8)
target_link_libraries(fortran_int8_built_module PRIVATE ssdrag::fortran)
ssdrag_set_warnings(fortran_int8_built_module)
add_test(NAME fortran.default_integer_8_built_module COMMAND fortran_int8_built_module)
