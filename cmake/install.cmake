# `cmake --install build --prefix P`: headers under P/include/blocksim, the shared library
# P/lib/libblocksim.so (with its version symlinks), the blocksim command, the thesis diagrams in
# P/share/blocksim/diagrams (searched after BLOCKSIM_PATH: engine::installed_diagrams_dir, found
# relative to libblocksim.so, so the tree may be moved or unpacked anywhere), and the package files
# P/lib/cmake/blocksim/blocksim{Config,ConfigVersion,Targets}.cmake, so that a consumer writes
# find_package(blocksim REQUIRED) and target_link_libraries(app PRIVATE blocksim::blocksim)
# (examples/consumer/), and a block plugin blocksim_add_block_library(NAME SOURCES...)
# (blocksimPlugin.cmake beside them, with the plugin's entry point plugin_entry.cpp;
# examples/plugin/).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS blocksim_shared
  EXPORT blocksimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS blocksim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY engine solvers blocks blocksim
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/blocksim
  FILES_MATCHING PATTERN "*.h"
  # The loader's and the compiler's internal headers are not part of the API.
  PATTERN "xml_loader_internal.h" EXCLUDE PATTERN "compile_passes.h" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/generated/engine/model/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/blocksim/engine/model)
install(EXPORT blocksimTargets NAMESPACE blocksim::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/blocksim)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/blocksimConfig.cmake.in
  ${PROJECT_BINARY_DIR}/blocksimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/blocksim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/blocksimConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/blocksimConfig.cmake
  ${PROJECT_BINARY_DIR}/blocksimConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/blocksimPlugin.cmake
  ${PROJECT_SOURCE_DIR}/cmake/plugin_entry.cpp
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/blocksim)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/diagrams/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/blocksim/diagrams)
install(FILES ${PROJECT_SOURCE_DIR}/CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
