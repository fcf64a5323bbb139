# `cmake --install BUILD --prefix P`: the public headers, tcbench::core and tcbench::cli, the stock
# tcbench executable, and the CMake package (P/lib/cmake/tcbench: tcbenchConfig.cmake, its version
# file and the exported targets). docs/extending.md shows a consumer.
include(CMakePackageConfigHelpers)

set(TCBENCH_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/tcbench)

install(TARGETS tcbench_core tcbench_cli EXPORT tcbenchTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS tcbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
# The one generated header, named as a file: a directory variable that were empty here would make
# install(DIRECTORY) copy the file system's root.
install(FILES ${TCBENCH_GENERATED_INCLUDE_DIR}/tcbench/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tcbench)
install(EXPORT tcbenchTargets NAMESPACE tcbench:: DESTINATION ${TCBENCH_INSTALL_CMAKEDIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/tcbenchConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/tcbenchConfig.cmake
                              INSTALL_DESTINATION ${TCBENCH_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tcbenchConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tcbenchConfig.cmake ${PROJECT_BINARY_DIR}/tcbenchConfigVersion.cmake
        DESTINATION ${TCBENCH_INSTALL_CMAKEDIR})
