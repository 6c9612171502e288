# `cmake --install <build> --prefix P`: the libraries and their headers as the CMake package
# omninav (P/lib/cmake/omninav, targets omninav::<module>), the omninav CLI, and the built-in
# worlds and calibrations as files in P/share/omninav. The ROS targets and the CLI's own library
# (app) are not part of the package.
include(CMakePackageConfigHelpers)

omninav_install_modules(common geometry camera calibrate tracking motion edges planes places robot
                        navigation pipeline navigator sim report)
install(TARGETS omninav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(OMNINAV_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/omninav)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/worlds/ DESTINATION ${OMNINAV_INSTALL_DATADIR}/worlds
        FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/calib/ DESTINATION ${OMNINAV_INSTALL_DATADIR}/calib
        FILES_MATCHING PATTERN "*.yaml" PATTERN "*.txt" PATTERN "*.png")

set(package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/omninav)
install(EXPORT omninavTargets NAMESPACE omninav:: DESTINATION ${package_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/omninavConfig.cmake.in
  ${CMAKE_BINARY_DIR}/omninavConfig.cmake INSTALL_DESTINATION ${package_dir}
  PATH_VARS OMNINAV_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/omninavConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/omninavConfig.cmake ${CMAKE_BINARY_DIR}/omninavConfigVersion.cmake
        DESTINATION ${package_dir})
