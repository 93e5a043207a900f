#pragma once
/// What a block plugin and its host must agree on (engine/loading/plugins.h): the blocksim
/// version, the C++ standard library and its ABI, and the layout of the types that cross
/// between them. A plugin exports its values as `blocksim_plugin_abi` (plugin_entry.cpp); the
/// host reads them with dlsym right after dlopen and refuses any difference before calling
/// anything of the plugin.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/registry.h"
#include "engine/model/version.h"

#define BLOCKSIM_PLUGIN_ABI_SYMBOL "blocksim_plugin_abi"
#define BLOCKSIM_PLUGIN_ENTRY_SYMBOL "blocksim_register_blocks"

#if defined(_LIBCPP_VERSION)
#define BLOCKSIM_PLUGIN_STD_LIBRARY "libc++"
#elif defined(_GLIBCXX_USE_CXX11_ABI) && _GLIBCXX_USE_CXX11_ABI
#define BLOCKSIM_PLUGIN_STD_LIBRARY "libstdc++ (C++11 ABI)"
#else
#define BLOCKSIM_PLUGIN_STD_LIBRARY "libstdc++ (old ABI)"
#endif

extern "C" {
/// The plugin's side of the agreement.
struct blocksim_plugin_abi_info {
  const char* version;      ///< BLOCKSIM_VERSION_STRING of the headers it was built with
  const char* std_library;  ///< BLOCKSIM_PLUGIN_STD_LIBRARY
  std::uint64_t layout;     ///< engine::plugin_layout_hash()
};
}

namespace engine {

/// The sizes and alignments of the types a plugin and its host share, mixed into one number: a
/// plugin compiled with other options or headers that change one of them has another.
constexpr std::uint64_t plugin_layout_hash() {
  std::uint64_t h = 14695981039346656037ull;
  for (const std::uint64_t v :
       {sizeof(std::string), alignof(std::string), sizeof(std::vector<double>),
        sizeof(BlockFactory), sizeof(BlockDoc), sizeof(ParamDoc), sizeof(PortDoc),
        sizeof(BlockType), sizeof(Block), alignof(Block), sizeof(Attributes),
        sizeof(std::unique_ptr<Block>), sizeof(void*), sizeof(long), sizeof(long double)}) {
    h ^= v;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace engine
