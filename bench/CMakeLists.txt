find_package(benchmark REQUIRED)
# One executable per bench/<unit>_benchmark.cpp (Google Benchmark).
file(GLOB TCBENCH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
foreach(source ${TCBENCH_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE tcbench::core benchmark::benchmark tcbench_warnings)
endforeach()
