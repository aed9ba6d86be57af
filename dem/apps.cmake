# The ssdrag-dem command-line program (run, check, info). Included by dem/CMakeLists.txt.
find_package(CLI11 CONFIG REQUIRED)
add_executable(ssdrag-dem ${CMAKE_CURRENT_SOURCE_DIR}/src/apps/dem_main.cpp
                          ${CMAKE_CURRENT_SOURCE_DIR}/src/apps/averaging_observer.cpp)
target_link_libraries(ssdrag-dem PRIVATE ssdrag::dem ssdrag_app_support)
ssdrag_set_warnings(ssdrag-dem)
install(TARGETS ssdrag-dem)
