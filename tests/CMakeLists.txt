find_package(GTest REQUIRED)
include(GoogleTest)
# One executable per tests/<unit>_test.cpp, so that a unit rebuilds and runs on its own:
#   cmake --build build/dev --target systems_test && build/dev/tests/systems_test
file(GLOB TCBENCH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The program of examples/ (a user's system and strategy on top of tcbench::cli), built here from the
# same sources as the user's program the extension tests run; CI also builds it out of tree against
# the installed package (.ci/run).
file(GLOB TCBENCH_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.cpp)
add_executable(example_tcbench ${TCBENCH_EXAMPLE_SOURCES})
target_link_libraries(example_tcbench PRIVATE tcbench::cli tcbench_warnings)
# A tcbench program with a terminal cost that crashes, for the crash-isolation tests.
add_executable(faulty_tcbench support/faulty_tcbench.cpp)
target_link_libraries(faulty_tcbench PRIVATE tcbench::cli tcbench_internal tcbench_warnings)
foreach(source ${TCBENCH_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE tcbench::core GTest::gtest_main GTest::gmock tcbench_warnings)
  # registration_test calls tcbench::main in-process.
  if(name STREQUAL "registration_test")
    target_link_libraries(${name} PRIVATE tcbench::cli)
  endif()
  # Tests are white-box: they may include the internal headers (lib/internal) and those private to a
  # folder of lib/src as well.
  target_link_libraries(${name} PRIVATE tcbench_internal)
  target_compile_definitions(${name} PRIVATE TCBENCH_BINARY="$<TARGET_FILE:tcbench>"
                                             TCBENCH_EXAMPLE_BINARY="$<TARGET_FILE:example_tcbench>"
                                             TCBENCH_FAULTY_BINARY="$<TARGET_FILE:faulty_tcbench>"
                                             TCBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} tcbench example_tcbench faulty_tcbench)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()
# The repository's shell scripts (the README's test command among them) must not fail by chance.
add_test(NAME scripts.early_exit_pipelines
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/early_exit_pipelines.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.early_exit_pipelines PROPERTIES LABELS unit)
# docs/extending.md shows the code of examples/ in full; the copies must stay the files CI builds.
add_test(NAME scripts.extending_code
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/extending_code_matches.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.extending_code PROPERTIES LABELS unit)
# A function longer than a screen mixes several steps; keep lib/ and tools/ below 60 lines a function.
add_test(NAME scripts.function_length
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check-function-length.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.function_length PROPERTIES LABELS unit)
# A page that names a moved or renamed file points at nothing; every path the docs name must exist.
add_test(NAME scripts.doc_paths
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/doc_paths_exist.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.doc_paths PROPERTIES LABELS unit)
