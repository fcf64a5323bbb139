# The tcbench CLI as a library, tcbench::cli: cli_main.cpp defines tcbench::main (dispatch and exit
# codes), one cmd_<verb>.cpp per verb. A user's executable that registers its own systems and
# strategies and calls tcbench::main is the full CLI (lib/include/tcbench/cli/main.hpp).
file(GLOB TCBENCH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tcbench/*.cpp)
list(REMOVE_ITEM TCBENCH_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tcbench/main.cpp)
add_library(tcbench_cli STATIC ${TCBENCH_CLI_SOURCES})
add_library(tcbench::cli ALIAS tcbench_cli)
set_target_properties(tcbench_cli PROPERTIES EXPORT_NAME cli)
# Its header, tcbench/cli/main.hpp, is among tcbench::core's public ones, so that tcbench/extend.hpp
# reaches it too.
target_include_directories(tcbench_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tcbench)
target_compile_definitions(tcbench_cli PRIVATE TCBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               TCBENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(tcbench_cli
  PUBLIC tcbench::core
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json $<BUILD_INTERFACE:tcbench_internal>
          $<BUILD_INTERFACE:tcbench_warnings>)

# The stock tcbench executable: the CLI with the built-in systems and strategies only.
add_executable(tcbench ${CMAKE_CURRENT_SOURCE_DIR}/tcbench/main.cpp)
target_link_libraries(tcbench PRIVATE tcbench::cli tcbench_warnings)
