file(GLOB BLOCKSIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(blocksim ${BLOCKSIM_CLI_SOURCES})
target_link_libraries(blocksim PRIVATE blocksim_api blocksim_report blocksim_plot blocksim_blocks blocksim_engine blocksim_warnings)
set_target_properties(blocksim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# --format mat (cli/mat_output.h): MATLAB v5 files through matio (Debian: libmatio-dev).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(MATIO IMPORTED_TARGET GLOBAL matio)
endif()
if(MATIO_FOUND)
  # matio is linked into the plugin blocksim_mat.so only (cli/mat/mat_plugin.h); blocksim (and
  # the Python module) dlopen it on the first .mat: its ~40 shared objects cost every other run
  # ~20 ms of start-up. Next to blocksim in the build tree, in lib/blocksim/ when installed.
  include(GNUInstallDirs)
  add_library(blocksim_mat MODULE mat/blocksim_mat.cpp)
  target_include_directories(blocksim_mat PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(blocksim_mat PRIVATE PkgConfig::MATIO blocksim_warnings)
  set_target_properties(blocksim_mat PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  install(TARGETS blocksim_mat LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/blocksim)
  file(RELATIVE_PATH _mat_reldir /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR}/blocksim)
  # The host side (cli/mat_output.cpp): what to dlopen, and where from relative to the host.
  add_library(blocksim_mat_host INTERFACE)
  target_compile_definitions(blocksim_mat_host INTERFACE BLOCKSIM_HAVE_MATIO
    BLOCKSIM_MAT_PLUGIN_NAME="$<TARGET_FILE_NAME:blocksim_mat>" BLOCKSIM_MAT_PLUGIN_RELDIR="${_mat_reldir}")
  target_link_libraries(blocksim_mat_host INTERFACE ${CMAKE_DL_LIBS})
  target_link_libraries(blocksim PRIVATE blocksim_mat_host)
  add_dependencies(blocksim blocksim_mat)
else()
  message(STATUS "matio not found: blocksim --format mat will report it")
endif()
