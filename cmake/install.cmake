# Install rules and a package config, so that find_package(ehsctl) gives ehs::core and ehs::io.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_ehs_targets ehs_core)
if(EHS_BUILD_APPS)
  list(APPEND _ehs_targets ehs_io ehsctl)
endif()
install(TARGETS ${_ehs_targets} EXPORT ehsctlTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ehs/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ehs FILES_MATCHING PATTERN "*.hpp")
install(EXPORT ehsctlTargets NAMESPACE ehs:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ehsctl)
configure_package_config_file(cmake/ehsctlConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ehsctlConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ehsctl)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ehsctlConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ehsctlConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/ehsctlConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ehsctl)
