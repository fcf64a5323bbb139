# The tcbench CLI: main.cpp dispatches, one cmd_<verb>.cpp per verb.
file(GLOB TCBENCH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tcbench/*.cpp)
add_executable(tcbench ${TCBENCH_CLI_SOURCES})
target_include_directories(tcbench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(tcbench PRIVATE TCBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TCBENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(tcbench PRIVATE tcbench::core CLI11::CLI11 nlohmann_json::nlohmann_json tcbench_warnings)
