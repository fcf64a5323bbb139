# An out-of-tree project that brings its own system and terminal-cost strategy to tcbench: it needs
# nothing of tcbench but its installed CMake package (docs/extending.md):
#   cmake --install tcbench/build/release --prefix /opt/tcbench
#   cmake -S examples -B build/example -DCMAKE_PREFIX_PATH=/opt/tcbench && cmake --build build/example
#   build/example/my-tcbench run examples/suite.toml --out out/example
cmake_minimum_required(VERSION 3.25)
project(tcbench_example LANGUAGES CXX)

find_package(tcbench 0.1 CONFIG REQUIRED)

# tcbench::cli brings tcbench::core and everything both need (C++20, Eigen, TBB, fmt, Ipopt, and the
# link option that puts tcbench's MUMPS lock into this executable).
add_executable(my-tcbench main.cpp pendulum.cpp scaled_lqr.cpp)
target_link_libraries(my-tcbench PRIVATE tcbench::cli)
