# Every .cpp under src/ belongs to the core library (one concept per header/source pair).
file(GLOB_RECURSE TCBENCH_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tcbench_core STATIC ${TCBENCH_CORE_SOURCES})
add_library(tcbench::core ALIAS tcbench_core)
set_target_properties(tcbench_core PROPERTIES EXPORT_NAME core)
# The public headers need C++20 (a consumer gets it with the target).
target_compile_features(tcbench_core PUBLIC cxx_std_20)
# tcbench/version.hpp is generated from the project version (into TCBENCH_GENERATED_INCLUDE_DIR, set
# by the top-level CMakeLists.txt).
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.hpp.in ${TCBENCH_GENERATED_INCLUDE_DIR}/tcbench/version.hpp
               @ONLY)
# include/ holds the public headers, the only ones installed: what a user's system, strategy and main
# need (tcbench/extend.hpp includes them all). internal/ holds the headers tcbench's own CLI, tests and
# benchmarks share with the library (the sweeper, suites, reports, I/O, the built-in strategies), and
# src/ the sources with the headers private to one folder; neither is installed, so both may change
# without breaking a user's build.
target_include_directories(tcbench_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${TCBENCH_GENERATED_INCLUDE_DIR}>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/internal ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The internal headers for tcbench's own CLI, tests, benchmarks and fuzzers; never exported (linked
# as $<BUILD_INTERFACE:tcbench_internal>).
add_library(tcbench_internal INTERFACE)
target_include_directories(tcbench_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/internal
                                                      ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Ipopt and toml++ are private, but a static library passes them on to the final link (the
# installed tcbenchConfig.cmake finds them again).
target_link_libraries(tcbench_core
  PUBLIC Eigen3::Eigen fmt::fmt TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::IPOPT tomlplusplus::tomlplusplus ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:tcbench_warnings>)
# dmumps_c (src/ocp/mumps_lock.cpp) must be defined in and exported from the final executable so
# that libipopt's import of dmumps_c binds to it (see tcbench/ocp/mumps_lock.hpp): --undefined pulls
# its object out of the archive even when nothing else would, --export-dynamic-symbol exports it.
# Both are usage requirements, so that every executable linking tcbench::core, a user's as well,
# gets the lock.
target_link_options(tcbench_core INTERFACE -Wl,--undefined=dmumps_c -Wl,--export-dynamic-symbol=dmumps_c)
