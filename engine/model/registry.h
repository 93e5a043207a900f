#pragma once
/// Block registry: XML type names -> factories and documentation.
///
/// Each block type is declared once, beside its block, by an engine::BlockRegistration (a
/// BlockDoc, the type's datasheet, and its factory); blocks::register_all() fills a Registry
/// with them. `blocksim blocks [TYPE]` prints the datasheets.

#include <functional>
#include <map>
#include <memory>
#include <source_location>
#include <string>
#include <vector>

#include "engine/model/block.h"

namespace engine {

class Attributes;

struct PortDoc {
  std::string name;
  std::string dir;          ///< "in" or "out"
  std::string size;         ///< "1", "3", "2x3", "n", "inherited", ...
  std::string unit;         ///< SI unit or "-"
  std::string description;
};

struct ParamDoc {
  std::string name;
  std::string type;           ///< "double", "int", "vector", "matrix", "string", "bool", "expr"
  /// The default as attribute text ("1", "[0 0 0]", "true"): what the factory applies when the
  /// attribute is absent (Attributes::get<T>(name)). "" when required. "(...)" when absence has
  /// a meaning that no value states ("(equal split)", "(unbounded)"): the factory then reads the
  /// parameter with has(), and the parentheses say what absence means.
  std::string default_value;
  std::string unit;
  std::string description;
  std::string example;        ///< a valid value used by the documentation self-test when required
  /// Allowed values, as the block's constructor enforces them: "finite", "> 0", ">= 0",
  /// "[lo, hi]", "(lo, hi)", "[lo, hi)", "(lo, hi]" (the datasheet self-test gives a value just
  /// outside and expects the block to refuse it), or free text the test does not read; "" any.
  std::string range = "";
};

struct BlockDoc {
  std::string type;       ///< XML type name == C++ class name
  std::string category;   ///< sources, math, continuous, discrete, nonlinear, control, cobot, arm
  std::string summary;    ///< one line
  /// Only what no instance declares: a numbered family ("in1..inN") or an optional port the
  /// example instance lacks. Every other port is described by its declaration in the block's
  /// constructor (Block::declare_input / declare_output).
  std::vector<PortDoc> ports = {};
  std::vector<ParamDoc> params;
  std::string equation;   ///< what it computes, plain text
  std::string reference;  ///< equation numbers (dissertation / SPEC), "" for generic blocks
  std::string notes;      ///< states, feedthrough, sample time, events
};

/// The factory of a block type: builds the block from its XML attributes. It reads each
/// parameter with `p.get<T>(name)` (the documented default when the attribute is absent) or
/// `p.require<T>(name)`; reading a parameter the type's BlockDoc does not list is a programming
/// error (ENGINE_DEMAND), so a parameter is documented wherever it is read.
using BlockFactory = std::function<std::unique_ptr<Block>(const std::string& id, Attributes&)>;

/// A block type: its documentation and its factory, declared once, beside the block.
struct BlockType {
  BlockDoc doc;
  BlockFactory factory;
  std::string declared_in;  ///< the source file of the declaration, from the source tree's root
};

class Registry {
 public:
  struct Entry {
    BlockDoc doc;
    BlockFactory factory;
    std::string declared_in;  ///< BlockType::declared_in ("" when added by hand)
    /// The block plugin that declared the type (its canonical path, engine/loading/plugins.h);
    /// "" for a built-in type or one added by hand.
    std::string plugin = "";
  };

  /// Register a type; a duplicate type name is a programming error (ENGINE_DEMAND).
  void add(BlockDoc doc, BlockFactory factory);
  void add(const BlockType& type);
  /// Add a type of the block plugin `plugin` (canonical path). Returns nullptr when it is added
  /// or already there from that same plugin (a diagram and --plugin naming one file), else the
  /// entry already registered under its name (a built-in, another plugin's), adding nothing.
  const Entry* add_from_plugin(const BlockType& type, const std::string& plugin);
  const Entry* find(const std::string& type) const;
  std::vector<std::string> types() const;
  /// Registered types closest to `type` (edit distance), best first, for "did you mean".
  std::vector<std::string> suggestions(const std::string& type, int max = 3) const;

 private:
  void insert(Entry entry);  // the one way in: checks the entry and that its type is new
  std::map<std::string, Entry> entries_;
};

/// Adds a block type to the built-in library at static initialisation. Each block's .cpp
/// defines one per type it provides, at namespace scope, named after the type:
///
///   const engine::BlockRegistration kStepRegistration{{.type = "Step", ...}, factory};
///
/// blocks::register_all() copies the built-in types into a Registry. The list is complete once
/// main() runs and is never written again.
///
/// The same declaration in a block plugin's source (compiled with BLOCKSIM_PLUGIN defined, as
/// blocksim_add_block_library does) adds the type to the plugin's own list instead, when the
/// plugin is loaded; the plugin's entry point (blocksim_register_blocks, plugin_entry.cpp)
/// hands that list to the host, which adds it to the registry of the model that loads it.
#ifndef BLOCKSIM_PLUGIN
class BlockRegistration {
 public:
  BlockRegistration(BlockDoc doc, BlockFactory factory,
                    std::source_location where = std::source_location::current());
};
#else
namespace plugin_detail {
/// The plugin's block types (defined in plugin_entry.cpp, one list per plugin).
std::vector<BlockType>& plugin_block_types();
}  // namespace plugin_detail
inline namespace plugin_side {  // another class than the host's, of the same spelling
class BlockRegistration {
 public:
  BlockRegistration(BlockDoc doc, BlockFactory factory,
                    std::source_location where = std::source_location::current()) {
    plugin_detail::plugin_block_types().push_back(
        {std::move(doc), std::move(factory), where.file_name()});
  }
};
}  // namespace plugin_side
#endif

/// The built-in block types registered so far, in registration order.
const std::vector<BlockType>& builtin_block_types();

/// Print one block's documentation (the `blocksim blocks TYPE` format).
std::string format_doc(const BlockDoc& doc);

}  // namespace engine
