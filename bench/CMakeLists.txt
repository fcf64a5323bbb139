find_package(benchmark REQUIRED)
# One executable, bench/tcbench_benchmarks, from every bench/*_benchmark.cpp plus benchmark_main.cpp
# (which adds the environment to the JSON context): one run gives one JSON file, and one baseline per
# machine (bench/baselines/) covers every benchmark.
file(GLOB TCBENCH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
add_executable(tcbench_benchmarks ${TCBENCH_BENCH_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/benchmark_main.cpp)
target_compile_definitions(tcbench_benchmarks PRIVATE TCBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      TCBENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(tcbench_benchmarks PRIVATE tcbench::core tcbench_internal benchmark::benchmark tcbench_warnings)
