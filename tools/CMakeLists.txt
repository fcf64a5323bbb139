add_executable(tcbench
  tcbench/main.cpp
  tcbench/cli_common.cpp
  tcbench/cmd_list.cpp
  tcbench/cmd_simulate.cpp
)
target_include_directories(tcbench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tcbench PRIVATE tcbench::core CLI11::CLI11 nlohmann_json::nlohmann_json tcbench_warnings)
