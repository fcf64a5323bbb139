find_package(GTest REQUIRED)
include(GoogleTest)
# One executable per tests/<unit>_test.cpp, so that a unit rebuilds and runs on its own:
#   cmake --build build/dev --target systems_test && build/dev/tests/systems_test
file(GLOB TCBENCH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${TCBENCH_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE tcbench::core GTest::gtest_main GTest::gmock tcbench_warnings)
  target_compile_definitions(${name} PRIVATE TCBENCH_BINARY="$<TARGET_FILE:tcbench>"
                                             TCBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} tcbench)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()
