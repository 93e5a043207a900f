file(GLOB BLOCKSIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(blocksim ${BLOCKSIM_CLI_SOURCES})
target_link_libraries(blocksim PRIVATE blocksim_api blocksim_report blocksim_plot blocksim_blocks blocksim_engine blocksim_warnings)
set_target_properties(blocksim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# --format mat: the .mat writer plugin (engine/output/mat_plugin/) is built with blocksim.
if(TARGET blocksim_mat)
  add_dependencies(blocksim blocksim_mat)
endif()
