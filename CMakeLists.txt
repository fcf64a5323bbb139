cmake_minimum_required(VERSION 3.25)
project(tcbench VERSION 0.1.0 LANGUAGES CXX)

# Options default on only when tcbench is the top-level project (fmt's habit), so that a
# consumer embedding tcbench does not build our tests or inherit -Werror.
set(TCBENCH_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(TCBENCH_BUILD_TESTS "Build the GoogleTest suite" ${TCBENCH_TOP_LEVEL})
option(TCBENCH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${TCBENCH_TOP_LEVEL})
option(TCBENCH_WERROR "Treat compiler warnings as errors" ${TCBENCH_TOP_LEVEL})
option(TCBENCH_SANITIZE "Sanitizers to enable: address,undefined or thread (empty: none)" "")
option(TCBENCH_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; with TCBENCH_SANITIZE)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
# Under TSan every library that synchronises threads must be instrumented, or its hand-offs look
# like races: the tsan preset finds the oneTBB that tools/build-tbb-tsan.sh builds.
if(TCBENCH_SANITIZE MATCHES "thread" AND NOT TBB_DIR MATCHES "/tbb-tsan/install/")
  message(FATAL_ERROR "TCBENCH_SANITIZE=thread needs an instrumented oneTBB, found ${TBB_DIR}: run "
                      "tools/build-tbb-tsan.sh, then configure with the tsan preset (from scratch: "
                      "rm -rf build/tsan)")
endif()
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(tcbench_warnings INTERFACE)
target_compile_options(tcbench_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                                  $<$<BOOL:${TCBENCH_WERROR}>:-Werror>
                                                  # GCC 12 reports -Wrestrict false positives inside
                                                  # libstdc++'s std::string at -O2 (GCC bug 105329).
                                                  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(TCBENCH_SANITIZE)
  target_compile_options(tcbench_warnings INTERFACE -fsanitize=${TCBENCH_SANITIZE} -fno-omit-frame-pointer
                                                    -fno-sanitize-recover=all)
  target_link_options(tcbench_warnings INTERFACE -fsanitize=${TCBENCH_SANITIZE})
  # Code that must know it runs under a sanitizer (the tests that count heap allocations by
  # replacing malloc, which cannot coexist with the sanitizers' own allocators) tests this one
  # macro: GCC defines __SANITIZE_ADDRESS__, clang 14 only answers __has_feature.
  target_compile_definitions(tcbench_warnings INTERFACE TCBENCH_SANITIZED=1)
endif()

include(GNUInstallDirs)
# tcbench/version.hpp is generated here (lib/CMakeLists.txt) and installed (cmake/install.cmake).
set(TCBENCH_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/lib/generated/include)
add_subdirectory(lib)
add_subdirectory(tools)
include(cmake/install.cmake)
if(TCBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TCBENCH_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(TCBENCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
