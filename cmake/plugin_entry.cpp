// The entry point of a block plugin, compiled into every plugin by blocksim_add_block_library
// (blocksimPlugin.cmake) with BLOCKSIM_PLUGIN defined: the block sources' declarations
// (engine::BlockRegistration, engine/model/registry.h) collect into this plugin's own list when
// it is loaded, and blocksim_register_blocks hands the list to the host (engine/loading/plugins.h),
// which first reads blocksim_plugin_abi and refuses a plugin built against another blocksim.
#include <vector>

#include "engine/loading/plugin_abi.h"
#include "engine/model/registry.h"

#ifndef BLOCKSIM_PLUGIN
#error "plugin_entry.cpp belongs to a block plugin: build it with blocksim_add_block_library"
#endif

// The version the plugin says it was built against: the headers' own, unless a test builds a
// plugin that claims another one.
#ifdef BLOCKSIM_PLUGIN_TEST_VERSION
#define BLOCKSIM_PLUGIN_BUILT_AGAINST BLOCKSIM_PLUGIN_TEST_VERSION
#else
#define BLOCKSIM_PLUGIN_BUILT_AGAINST BLOCKSIM_VERSION_STRING
#endif

namespace engine::plugin_detail {

std::vector<BlockType>& plugin_block_types() {
  static std::vector<BlockType> list;  // filled while the plugin is loaded, then only read
  return list;
}

}  // namespace engine::plugin_detail

extern "C" {

__attribute__((visibility("default"))) extern const blocksim_plugin_abi_info blocksim_plugin_abi;
const blocksim_plugin_abi_info blocksim_plugin_abi = {
    BLOCKSIM_PLUGIN_BUILT_AGAINST, BLOCKSIM_PLUGIN_STD_LIBRARY, engine::plugin_layout_hash()};

/// Appends this plugin's block types to `out`.
__attribute__((visibility("default"))) void blocksim_register_blocks(
    std::vector<engine::BlockType>* out) {
  const auto& types = engine::plugin_detail::plugin_block_types();
  out->insert(out->end(), types.begin(), types.end());
}

}  // extern "C"
