find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(tcbench_tests
  systems_test.cpp
)
target_link_libraries(tcbench_tests PRIVATE tcbench::core GTest::gtest_main tcbench_warnings)
gtest_discover_tests(tcbench_tests DISCOVERY_TIMEOUT 60)
