add_library(tcbench_core STATIC
  src/box.cpp
  src/stage_cost.cpp
  src/lqr.cpp
  src/stopwatch.cpp
  src/closed_loop.cpp
  src/reference.cpp
  src/systems/catalog.cpp
  src/systems/linear.cpp
  src/systems/orbital.cpp
  src/systems/chen_allgower.cpp
  src/systems/nevistic_primbs.cpp
  src/systems/quadruple_tank.cpp
  src/ocp/solve_status.cpp
  src/ocp/ipopt_solver.cpp
  src/ocp/mumps_lock.cpp
  src/terminal/certificate.cpp
  src/terminal/option_reader.cpp
  src/terminal/basic_strategies.cpp
  src/terminal/strategy_registry.cpp
)
add_library(tcbench::core ALIAS tcbench_core)
target_include_directories(tcbench_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tcbench_core
  PUBLIC Eigen3::Eigen fmt::fmt TBB::tbb
  PRIVATE PkgConfig::IPOPT ${CMAKE_DL_LIBS} tcbench_warnings)
# dmumps_c (mumps_lock.cpp) must be exported from the final executable so that libipopt binds to it.
target_link_options(tcbench_core INTERFACE -Wl,--export-dynamic-symbol=dmumps_c)
