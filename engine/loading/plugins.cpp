#include "engine/loading/plugins.h"

#include <dlfcn.h>

#include <filesystem>
#include <map>
#include <mutex>

#include "engine/infra/file_read.h"
#include "engine/infra/sha256.h"
#include "engine/infra/shared_object.h"
#include "engine/loading/plugin_abi.h"

namespace engine {

namespace {

using RegisterBlocks = void (*)(std::vector<BlockType>*);

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Every plugin loaded by this process, by canonical path (and what refused one, so that a
// refused file is not opened again within the process).
struct Cache {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const Plugin>> loaded;
};

Cache& cache() {
  static Cache* c = new Cache;  // never destroyed: plugins stay loaded until the process ends
  return *c;
}

std::shared_ptr<const Plugin> open_plugin(const std::string& canon) {
  const std::string who = "plugin " + quoted(canon);
  if (std::string why = shared_object_problem(canon); !why.empty()) {
    if (const std::string named = quoted(canon) + ": "; why.rfind(named, 0) == 0)
      why.erase(0, named.size());  // the file is named once, in `who`
    throw PluginError(who + ": " + why);
  }
  auto p = std::make_shared<Plugin>();
  p->path = canon;
  try {
    p->sha256 = sha256_hex(read_regular_file(canon, kMaxPluginFileBytes, "plugin"));
  } catch (const FileReadError& e) {
    throw PluginError(who + ": " + e.what());
  }
  // RTLD_LOCAL: the plugin's own symbols stay its own (two plugins may both define a helper of
  // the same name); RTLD_NOW: an unresolved symbol is an error here, not later in a run.
  void* h = dlopen(canon.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* err = dlerror();
    throw PluginError(who + ": cannot be loaded: " + (err ? err : "unknown dlopen error"));
  }
  // Never dlclose'd, not even when refused: its static initialisers have run and may have
  // registered destructors; a refused plugin stays mapped and unused.
  dlerror();
  const auto* abi = static_cast<const blocksim_plugin_abi_info*>(dlsym(h, BLOCKSIM_PLUGIN_ABI_SYMBOL));
  const auto entry = reinterpret_cast<RegisterBlocks>(dlsym(h, BLOCKSIM_PLUGIN_ENTRY_SYMBOL));
  if (!abi || !entry)
    throw PluginError(who + ": not a blocksim block plugin (no " +
                      (abi ? std::string(BLOCKSIM_PLUGIN_ENTRY_SYMBOL) + "()"
                           : std::string(BLOCKSIM_PLUGIN_ABI_SYMBOL)) +
                      " in it; a plugin is built with blocksim_add_block_library)");
  const std::string version = abi->version ? abi->version : "(none)";
  if (version != BLOCKSIM_VERSION_STRING)
    throw PluginError(who + ": built against blocksim " + version + ", this is blocksim " +
                      BLOCKSIM_VERSION_STRING + "; build it again against this blocksim");
  const std::string lib = abi->std_library ? abi->std_library : "(none)";
  if (lib != BLOCKSIM_PLUGIN_STD_LIBRARY || abi->layout != plugin_layout_hash())
    throw PluginError(who + ": built against blocksim " + version + " with " + lib +
                      " and type layout " + std::to_string(abi->layout) +
                      ", but this blocksim " BLOCKSIM_VERSION_STRING " uses " +
                      BLOCKSIM_PLUGIN_STD_LIBRARY + " and type layout " +
                      std::to_string(plugin_layout_hash()) +
                      "; build it again with the compiler and options of this blocksim");
  entry(&p->types);
  std::map<std::string, int> seen;
  for (const BlockType& t : p->types) {
    if (t.doc.type.empty() || !t.factory)
      throw PluginError(who + ": declares a block type without a name or a factory");
    if (++seen[t.doc.type] > 1)
      throw PluginError(who + ": declares block type " + quoted(t.doc.type) + " twice");
  }
  if (p->types.empty()) throw PluginError(who + ": declares no block type");
  return p;
}

}  // namespace

std::shared_ptr<const Plugin> load_block_plugin(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path real = std::filesystem::canonical(path, ec);
  if (ec) throw PluginError("plugin " + quoted(path) + ": cannot open it: " + ec.message());
  const std::string canon = real.string();
  Cache& c = cache();
  const std::lock_guard<std::mutex> lock(c.mutex);
  if (auto it = c.loaded.find(canon); it != c.loaded.end()) return it->second;
  auto p = open_plugin(canon);
  c.loaded.emplace(canon, p);
  return p;
}

void add_plugin_types(Registry& registry, const Plugin& plugin) {
  for (const BlockType& t : plugin.types)  // checked first: all or nothing
    if (const Registry::Entry* there = registry.find(t.doc.type); there && there->plugin != plugin.path)
      throw PluginError("plugin " + quoted(plugin.path) + ": block type " + quoted(t.doc.type) +
                        " is already declared by " +
                        (there->plugin.empty() ? std::string("blocksim's built-in blocks")
                                               : "plugin " + quoted(there->plugin)) +
                        "; a type name is declared once (rename one of them)");
  for (const BlockType& t : plugin.types) registry.add_from_plugin(t, plugin.path);
}

const char* plugin_host_version() { return BLOCKSIM_VERSION_STRING; }

}  // namespace engine
