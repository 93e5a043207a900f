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

# The manual page and the bash completion, printed by the built command from its option table
# (cli/reference.h), and where they are installed.
set(_blocksim_man_page ${CMAKE_CURRENT_BINARY_DIR}/blocksim.1)
set(_blocksim_completion ${CMAKE_CURRENT_BINARY_DIR}/blocksim.bash)
add_custom_command(OUTPUT ${_blocksim_man_page} ${_blocksim_completion}
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:blocksim> -DFORMAT=man -DOUT=${_blocksim_man_page}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/write_reference.cmake
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:blocksim> -DFORMAT=bash
          -DOUT=${_blocksim_completion} -P ${CMAKE_CURRENT_SOURCE_DIR}/write_reference.cmake
  DEPENDS blocksim ${CMAKE_CURRENT_SOURCE_DIR}/write_reference.cmake
  COMMENT "Writing blocksim.1 and blocksim.bash"
  VERBATIM)
add_custom_target(blocksim_man ALL DEPENDS ${_blocksim_man_page} ${_blocksim_completion})
# tests/cli/completion_test.sh sources the completion written here.
set_target_properties(blocksim_man PROPERTIES
  BLOCKSIM_MAN_PAGE ${_blocksim_man_page} BLOCKSIM_COMPLETION ${_blocksim_completion})
install(FILES ${_blocksim_man_page} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${_blocksim_completion}
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME blocksim)
