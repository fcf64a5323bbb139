# Every .cpp under src/ belongs to the core library (one concept per header/source pair).
file(GLOB_RECURSE TCBENCH_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tcbench_core STATIC ${TCBENCH_CORE_SOURCES})
add_library(tcbench::core ALIAS tcbench_core)
target_include_directories(tcbench_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tcbench_core
  PUBLIC Eigen3::Eigen fmt::fmt TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::IPOPT tomlplusplus::tomlplusplus ${CMAKE_DL_LIBS} tcbench_warnings)
# dmumps_c (src/ocp/mumps_lock.cpp) must be exported from the final executable so that libipopt's
# import of dmumps_c binds to it (see tcbench/ocp/mumps_lock.hpp).
target_link_options(tcbench_core INTERFACE -Wl,--export-dynamic-symbol=dmumps_c)
