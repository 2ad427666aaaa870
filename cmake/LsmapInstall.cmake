# Install rules and the exported package: find_package(lsmap) -> lsmap::engine.
include(CMakePackageConfigHelpers)
install(EXPORT lsmapTargets NAMESPACE lsmap::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lsmap)
configure_package_config_file(cmake/lsmapConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/lsmapConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lsmap)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lsmapConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lsmapConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/lsmapConfigVersion.cmake
              cmake/FindCHOLMOD.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lsmap)
