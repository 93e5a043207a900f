# --format mat (engine/output/mat_output.h): MATLAB v5 files through matio (Debian: libmatio-dev).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(MATIO IMPORTED_TARGET GLOBAL matio)
endif()
if(MATIO_FOUND)
  # matio is linked into the plugin blocksim_mat.so only (mat_plugin.h); the blocksim command
  # and the Python module dlopen it on the first .mat: its ~40 shared objects cost every other
  # run ~20 ms of start-up. Next to blocksim in the build tree, in lib/blocksim/ when installed.
  include(GNUInstallDirs)
  add_library(blocksim_mat MODULE blocksim_mat.cpp)
  target_include_directories(blocksim_mat PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(blocksim_mat PRIVATE PkgConfig::MATIO blocksim_warnings)
  set_target_properties(blocksim_mat PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  install(TARGETS blocksim_mat LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/blocksim)
  file(RELATIVE_PATH _mat_reldir /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR}/blocksim)
  # The host side (engine/output/mat_output.cpp, in blocksim_engine): what to dlopen, and where
  # from relative to the executable or module it is linked into. A host that writes .mat files
  # (the blocksim command, the Python module) depends on blocksim_mat so that it is built.
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/../mat_output.cpp
    TARGET_DIRECTORY blocksim_engine PROPERTIES COMPILE_DEFINITIONS
    "BLOCKSIM_HAVE_MATIO;BLOCKSIM_MAT_PLUGIN_NAME=\"$<TARGET_FILE_NAME:blocksim_mat>\";BLOCKSIM_MAT_PLUGIN_RELDIR=\"${_mat_reldir}\"")
  target_link_libraries(blocksim_engine PRIVATE ${CMAKE_DL_LIBS})
else()
  message(STATUS "matio not found: blocksim --format mat will report it")
endif()
