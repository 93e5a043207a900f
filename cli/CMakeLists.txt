file(GLOB BLOCKSIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(blocksim ${BLOCKSIM_CLI_SOURCES})
# The engine, the blocks and blocksim/blocksim.h come from libblocksim.so (blocksim/CMakeLists.txt),
# the one copy a block plugin loaded by the command links against too: found beside the command
# in the build tree, in ../lib (the install tree's libdir from its bindir) when installed.
target_link_libraries(blocksim PRIVATE blocksim_shared blocksim_report blocksim_plot blocksim_anim blocksim_warnings)
include(GNUInstallDirs)
file(RELATIVE_PATH _blocksim_lib_rel /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(blocksim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  INSTALL_RPATH "$ORIGIN/${_blocksim_lib_rel}")
# --format mat: the .mat writer plugin (engine/output/mat_plugin/) is built with blocksim.
if(TARGET blocksim_mat)
  add_dependencies(blocksim blocksim_mat)
endif()
