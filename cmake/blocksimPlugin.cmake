# blocksim_add_block_library(NAME [SOURCES] source...): a block plugin, a shared library of block
# types for blocksim (docs/writing-blocks.md, docs/adding-a-block.md "As a plugin"). Each source
# declares its types exactly as a built-in block does (engine::BlockRegistration); the plugin
# is loaded with `<plugin file="libNAME.so"/>` in a diagram, `blocksim run --plugin libNAME.so`,
# blocksim::Options::plugins or blocksim.load(..., plugins=[...]).
#
#   find_package(blocksim REQUIRED)
#   blocksim_add_block_library(myblocks SOURCES friction.cpp motor.cpp)   # -> libmyblocks.so
#
# The plugin links libblocksim.so (blocksim::blocksim), the one copy of the engine its host has
# too; it exports only its entry point and ABI record (plugin_entry.cpp, added here), the rest
# is hidden.
set(_blocksim_plugin_entry "${CMAKE_CURRENT_LIST_DIR}/plugin_entry.cpp")
# The target a plugin links: the installed package's; blocksim's own build sets its shared
# library target here before building its test plugins.
if(NOT DEFINED BLOCKSIM_PLUGIN_LINK_TARGET)
  set(BLOCKSIM_PLUGIN_LINK_TARGET blocksim::blocksim)
endif()

function(blocksim_add_block_library name)
  cmake_parse_arguments(PARSE_ARGV 1 _bp "" "" "SOURCES")
  set(_sources ${_bp_SOURCES} ${_bp_UNPARSED_ARGUMENTS})
  if(NOT _sources)
    message(FATAL_ERROR "blocksim_add_block_library(${name}): no SOURCES (the block sources)")
  endif()
  add_library(${name} MODULE ${_sources} ${_blocksim_plugin_entry})
  target_link_libraries(${name} PRIVATE ${BLOCKSIM_PLUGIN_LINK_TARGET})
  target_compile_features(${name} PRIVATE cxx_std_20)
  target_compile_definitions(${name} PRIVATE BLOCKSIM_PLUGIN)
  set_target_properties(${name} PROPERTIES CXX_EXTENSIONS OFF CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
endfunction()
