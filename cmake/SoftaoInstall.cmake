# cmake --install: headers, versioned libraries and a package config, so that another project can
# find_package(softao) and link softao::raster / softao::ao.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS softao_raster softao_ao EXPORT softaoTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY raster/include/softao ao/include/softao DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT softaoTargets NAMESPACE softao:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softao)
configure_package_config_file(cmake/softaoConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/softaoConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softao)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/softaoConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)  # see SOFTAO_SOVERSION: 0.x minor versions may break the API
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/softaoConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/softaoConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softao)
