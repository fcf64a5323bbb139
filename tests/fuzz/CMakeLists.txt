# libFuzzer targets (clang only). The asan preset enables them (TCBENCH_FUZZ): each target links the
# ASan + UBSan library of that build, so CI compiles the library once for the sanitizer tests and
# the fuzzers together.
#   cmake --preset asan && cmake --build build/asan --target csv_fuzzer suite_fuzzer
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TCBENCH_FUZZ needs clang (libFuzzer); configure with CMAKE_CXX_COMPILER=clang++")
endif()

# Coverage feedback only where the fuzzed code lives: instrumenting the whole library (trace-cmp on
# every comparison) would slow the closed-loop tests of the same build several-fold.
set(lib_src ${PROJECT_SOURCE_DIR}/lib/src)
file(GLOB fuzzed_suite_sources ${lib_src}/suite/*.cpp)
set_source_files_properties(${lib_src}/io/csv.cpp ${lib_src}/io/toml_reader.cpp ${fuzzed_suite_sources}
                            DIRECTORY ${PROJECT_SOURCE_DIR}/lib
                            PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)

foreach(target csv suite)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
  target_link_libraries(${target}_fuzzer PRIVATE tcbench::core tcbench_internal tcbench_warnings)
  target_compile_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
