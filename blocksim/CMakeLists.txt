# The library entry point (blocksim/blocksim.h): it registers every block library, so it stands
# above blocks/ like the command line does. Exported as blocksim::blocksim (see the top level).
add_library(blocksim_api model.cpp sweep.cpp free_inputs.cpp)
find_package(Threads REQUIRED)
target_include_directories(blocksim_api PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/blocksim>)
target_compile_features(blocksim_api PUBLIC cxx_std_20)
target_link_libraries(blocksim_api PUBLIC blocksim_blocks blocksim_engine Threads::Threads PRIVATE blocksim_warnings)
set_target_properties(blocksim_api PROPERTIES EXPORT_NAME blocksim)
add_library(blocksim::blocksim ALIAS blocksim_api)
