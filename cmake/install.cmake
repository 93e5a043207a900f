# `cmake --install build --prefix P`: headers under P/include/blocksim, the libraries, the
# blocksim command, and the package files P/lib/cmake/blocksim/blocksim{Config,ConfigVersion,
# Targets}.cmake, so that a consumer writes find_package(blocksim REQUIRED) and
# target_link_libraries(app PRIVATE blocksim::blocksim) (examples/consumer/).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS blocksim_api blocksim_blocks blocksim_block_library blocksim_engine blocksim_solvers blocksim_warnings
  EXPORT blocksimTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS blocksim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY engine solvers blocks blocksim
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/blocksim
  FILES_MATCHING PATTERN "*.h"
  # The loader's and the compiler's internal headers are not part of the API.
  PATTERN "xml_loader_internal.h" EXCLUDE PATTERN "compile_passes.h" EXCLUDE)
install(EXPORT blocksimTargets NAMESPACE blocksim::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/blocksim)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/blocksimConfig.cmake.in
  ${PROJECT_BINARY_DIR}/blocksimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/blocksim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/blocksimConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/blocksimConfig.cmake
  ${PROJECT_BINARY_DIR}/blocksimConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/blocksim)
