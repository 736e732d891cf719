find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(tumble_test_main STATIC support/catch_main.cpp)
target_link_libraries(tumble_test_main PUBLIC Catch2::Catch2)
target_include_directories(tumble_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(tumble_test_main PUBLIC
  TUMBLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TUMBLE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

# Tier 1: unit tests (fractions of a second each).
file(GLOB_RECURSE UNIT_SOURCES CONFIGURE_DEPENDS unit/*.cpp)
add_executable(tumble_unit_tests ${UNIT_SOURCES})
target_link_libraries(tumble_unit_tests PRIVATE tumble_test_main tumble_case tumble_warnings)
catch_discover_tests(tumble_unit_tests TEST_PREFIX "unit: ")
