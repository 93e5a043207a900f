#pragma once
/// Block plugins: shared libraries of block types built against the installed package
/// (blocksim_add_block_library, cmake/blocksimPlugin.cmake; docs/adding-a-block.md "As a
/// plugin"), loaded by `<plugin file="..."/>` in a diagram, `--plugin FILE`,
/// blocksim::Options::plugins or Python's `plugins=`.
///
/// A plugin is loaded once per process (by canonical path; a second load of the same file is
/// the first one's) and never unloaded: its blocks and factories point into its code. Before
/// anything of it reaches the host, its ABI record (engine/loading/plugin_abi.h) must equal the
/// host's: the same blocksim version, C++ standard library and type layout. Its types are added
/// to the registry of the model that loads it only, so loading a plugin in one model changes no
/// other model. Safe to call from several threads at once.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/model/registry.h"

namespace engine {

/// Why a plugin could not be loaded or added; the message names the file, not where it was
/// asked for (the caller adds that).
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Plugin {
  std::string path;    ///< canonical
  std::string sha256;  ///< of the file as it was loaded
  std::vector<BlockType> types;
};

/// Load the plugin at `path` (an existing file; canonicalised) or return the one loaded from it
/// before. Throws PluginError: not a whole ELF shared object, dlopen's error, no entry point
/// (not a blocksim plugin), or built against another blocksim ("built against blocksim 0.3.0,
/// this is blocksim 0.4.0").
std::shared_ptr<const Plugin> load_block_plugin(const std::string& path);

/// Add every type of `plugin` to `registry`. Throws PluginError naming both when a type is
/// already registered by a built-in or another plugin (and adds none of the plugin's types).
void add_plugin_types(Registry& registry, const Plugin& plugin);

/// This blocksim's version as plugins record it ("0.1.0").
const char* plugin_host_version();

}  // namespace engine
