# An outside project that uses an installed ssdrag, as a CFD code would.
cmake_minimum_required(VERSION 3.25)
project(ssdrag_consumer LANGUAGES NONE)
# All three languages, or one alone: a C-only or Fortran-only code links ssdrag without the C++ compiler
# (for a static libssdrag.a the C++ runtime then comes from ssdrag::closure's link interface).
set(SSDRAG_CONSUMER_LANGUAGES C CXX Fortran CACHE STRING "Languages the consumer enables (C, CXX, Fortran)")
foreach(lang IN LISTS SSDRAG_CONSUMER_LANGUAGES)
  enable_language(${lang})
endforeach()
find_package(ssdrag CONFIG REQUIRED)

if(CXX IN_LIST SSDRAG_CONSUMER_LANGUAGES)
  add_executable(consumer_cpp consumer.cpp)
  target_link_libraries(consumer_cpp PRIVATE ssdrag::closure)
endif()
if(C IN_LIST SSDRAG_CONSUMER_LANGUAGES)
  add_executable(consumer_c consumer.c)
  target_link_libraries(consumer_c PRIVATE ssdrag::closure)
endif()
if(Fortran IN_LIST SSDRAG_CONSUMER_LANGUAGES)
  add_executable(consumer_fortran consumer.f90)
  target_link_libraries(consumer_fortran PRIVATE ssdrag::fortran)
endif()
