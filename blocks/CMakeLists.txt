# Every .cpp under blocks/ belongs to the block library; each category folder has a register.cpp
# that adds its types to a Registry (see blocks/register_all.h).
file(GLOB_RECURSE BLOCKSIM_BLOCK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(blocksim_blocks ${BLOCKSIM_BLOCK_SOURCES})
target_include_directories(blocksim_blocks PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/blocksim>)
target_compile_features(blocksim_blocks PUBLIC cxx_std_20)
target_link_libraries(blocksim_blocks PUBLIC blocksim_engine PRIVATE muparser::muparser blocksim_warnings)
