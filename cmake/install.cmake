# Install rules and a package config, so that find_package(ehsctl) gives ehs::core and ehs::io.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_ehs_targets ehs_core)
if(EHS_BUILD_APPS)
  list(APPEND _ehs_targets ehs_io ehsctl)
  if(TARGET ehsctl_full)
    list(APPEND _ehs_targets ehsctl_full)
  endif()
endif()
install(TARGETS ${_ehs_targets} EXPORT ehsctlTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ehs/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ehs FILES_MATCHING PATTERN "*.hpp")
if(TARGET ehs_c)
  # The C API: libehs.so.0 (+ the libehs.so link), libehs.a and ehs/c/ehs.h.
  install(TARGETS ehs_c ehs_c_static EXPORT ehsctlTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES ehs/c/ehs.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ehs/c)
  # The FMU binaries where `ehsctl fmu` looks for them (prefix/lib/ehsctl/fmu), and the paper's FMUs.
  install(TARGETS ehs_fmu_controller ehs_fmu_plant ehs_fmu_reference LIBRARY DESTINATION lib/ehsctl/fmu)
  install(FILES ${CMAKE_BINARY_DIR}/fmu/ehs_controller.fmu ${CMAKE_BINARY_DIR}/fmu/ehs_plant.fmu
          ${CMAKE_BINARY_DIR}/fmu/ehs_reference.fmu
          DESTINATION ${CMAKE_INSTALL_DATADIR}/ehsctl/fmu)
endif()
install(EXPORT ehsctlTargets NAMESPACE ehs:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ehsctl)
configure_package_config_file(cmake/ehsctlConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ehsctlConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ehsctl)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ehsctlConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ehsctlConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/ehsctlConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ehsctl)
