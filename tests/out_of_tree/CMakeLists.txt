# A held-out user project, kept apart from examples/: a plant that is none of the built-ins (a forced
# Van der Pol oscillator) and a strategy of its own, written against the installed package the way
# docs/extending.md tells a reader to. tools/check-out-of-tree.sh builds it and checks, as a user
# would see them, that tcbench's defaults, horizons, verdicts and messages are this plant's and this
# program's, not the orbital benchmark's or the stock binary's.
cmake_minimum_required(VERSION 3.25)
project(tcbench_out_of_tree LANGUAGES CXX)

find_package(tcbench 0.1 CONFIG REQUIRED)

add_library(vdp_additions STATIC van_der_pol.cpp lyapunov_quadratic.cpp)
target_link_libraries(vdp_additions PUBLIC tcbench::cli)

# The program as docs/extending.md writes it: TCBENCH_MAIN(setup), so every mode registers.
add_executable(vdp-tcbench main.cpp)
target_link_libraries(vdp-tcbench PRIVATE vdp_additions)

# The mistake of the issue that led to this project: a main of its own that registers only when it
# is started with a verb, so the sweep's worker processes start without the plant.
add_executable(vdp-tcbench-partial partial_main.cpp)
target_link_libraries(vdp-tcbench-partial PRIVATE vdp_additions)
