#pragma once
/// Every settable parameter of a loaded diagram, by its dotted path in the flattened diagram,
/// and the `--set PATH=VALUE` overrides that address them.
///
///   path              what it names
///   mu                a <param> of the top file (top-level params keep their short names)
///   loop.G3           the <param> G3 of subsystem instance `loop` (file or inline)
///   loop.ctrl.G3      the same two levels down
///   loop.plant.q0     attribute q0 of block `plant` inside `loop`
///
/// What `--set sub.p=V` means: V replaces the value of parameter p *inside* instance `sub`,
/// whatever the including file wrote on the <subsystem> element (precedence: --set, then the
/// subsystem element's attribute, then the <param>'s own value). V is an expression evaluated
/// where that <param> stands (over the params before it), like a top-level --set. Everything
/// evaluated after it in that scope and below (later params, block attributes, subsystem
/// attributes passed further down) sees the new value. `--set blk.attr=V` replaces (or adds)
/// one block attribute; V is evaluated in the block's scope like the attribute as written.
///
/// The XML loader fills a ParameterTable while it flattens (engine/loading/xml_loader.h) and leaves it
/// on the top Diagram; `blocksim params FILE` prints it, the run record stores it.

#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "engine/infra/errors.h"
#include "engine/loading/expression.h"
#include "engine/infra/hash_index.h"

namespace engine {

/// The scope a dotted path stands in, with its trailing dot: "loop.plant.q0" -> "loop.plant.",
/// "mu" -> "" (the top level). Parameters of one scope share this prefix.
std::string own_prefix(const std::string& path);

/// A file read while loading: its path as opened and its SHA-256.
struct FileRecord {
  std::string path;
  std::string sha256;
};

/// A block plugin a load used (engine/loading/plugins.h), for the run record.
struct PluginRecord {
  std::string file;    ///< as written (<plugin file=...>, --plugin)
  std::string path;    ///< the file opened
  std::string sha256;  ///< of its bytes
};

class Registry;  // engine/model/registry.h

struct ParameterEntry {
  enum class Kind { kParam, kAttribute };
  std::string path;
  Kind kind = Kind::kParam;
  std::string type;        ///< params: "number" | "string"; attributes: the datasheet type
  std::string unit;        ///< "" when not given
  SourceLoc defined;       ///< the <param> or <block> element
  SourceLoc set_at;        ///< where the expression in effect was written, if not `defined`
  std::string origin;      ///< "file", "subsystem" (the including element) or "--set"
  std::string expression;  ///< text in effect (after ${} substitution for attributes)
  std::string value;       ///< evaluated and formatted ("10", "[1 2 3]"), or the text
  std::vector<std::string> feeds;  ///< paths of the params/attributes whose text uses it

  // What engine/compiling/reinit.h needs to evaluate the entry again without loading the files.
  /// How `source` becomes the value (the loader's rules, engine/loading/xml_loader_params.cpp):
  ///   kNumber             evaluate(source)               a number <param> or its --set
  ///   kSubstitutedNumber  evaluate(substitute(source))   a number <param> given by the
  ///                                                      including <subsystem> element
  ///   kText               source as it is                a --set of a string <param>
  ///   kSubstitutedText    substitute(source)             a string <param> (file or element)
  ///   kAttribute          substitute(source), then evaluated unless the datasheet type is
  ///                       textual                        a block attribute
  enum class Eval { kNumber, kSubstitutedNumber, kText, kSubstitutedText, kAttribute };
  Eval eval = Eval::kNumber;
  std::string source;  ///< the text in effect before `${}` substitution
  std::string scope;   ///< prefix of the scope `source` is evaluated in ("" top, "loop.")
  Value number;        ///< number params: the value (`value` is its formatted text)
  std::vector<std::size_t> uses;  ///< the params `source` names (indices, all earlier)
  /// Params: also named by a block type, a subsystem file, a port address or a <log> (a change
  /// compiles anew), or by a run setting of the top <diagram> (a change loads anew).
  bool structure = false;
  bool setting = false;
  int block = -1;  ///< attributes: index into ParameterTable::blocks()
};

/// A block as the loader made it, for engine/compiling/reinit.h to make it again.
struct BlockSource {
  std::string qid;    ///< qualified id ("loop.plant")
  std::string id;     ///< id in its scope ("plant")
  std::string type;   ///< after `${}` substitution
  std::string scope;  ///< prefix of its scope ("loop.")
  std::vector<std::size_t> attributes;  ///< its attribute entries, in document order
};

class ParameterTable {
 public:
  /// Declare a scope instance: `prefix` "" for the top, "loop." below; `inherits` when it also
  /// sees its parent's params (inline subsystems).
  void add_scope(const std::string& prefix, const std::string& parent_prefix, bool inherits);
  /// Add an entry (a later entry with the same path replaces the earlier one).
  ParameterEntry& add(ParameterEntry entry);
  /// The same, returning the entry's index in entries().
  std::size_t add_index(ParameterEntry entry);
  /// Room for `entries` more entries and `blocks` more blocks (the loader counts them first,
  /// so 100k entries are not copied while the table grows).
  void reserve(std::size_t entries, std::size_t blocks);
  /// Record that the text of `user` (a path) uses the params it names, as seen from `prefix`
  /// (`name[k]` and `name__k` name `name`); the entry added for `user` gets them as its uses.
  void note_uses(const std::string& prefix, const std::string& text, const std::string& user);
  /// The same for `user`, an entry about to be add()ed: its uses go straight into user.uses.
  void note_uses(const std::string& prefix, const std::string& text, ParameterEntry& user);
  /// Mark the params `text` names (as seen from `prefix`) as used by the structure, or by a run
  /// setting (`setting`).
  void note_structure(const std::string& prefix, const std::string& text, bool setting = false);
  /// Add a block; its attribute entries are added after it, with ParameterEntry::block set.
  int add_block(BlockSource block);

  const ParameterEntry* find(const std::string& path) const;
  /// Index of `path` in entries(), -1 when absent.
  long index_of(const std::string& path) const;
  const std::vector<ParameterEntry>& entries() const { return entries_; }
  ParameterEntry& entry(std::size_t i) { return entries_[i]; }
  const std::vector<BlockSource>& blocks() const { return blocks_; }
  /// Record entry `path` (added) as the next attribute of block `block`.
  void attach_attribute(int block, const std::string& path) {
    const long i = index_of(path);
    if (i < 0)
      throw std::out_of_range("no parameter entry '" + path + "'");
    attach_attribute(block, static_cast<std::size_t>(i));
  }
  /// The same for the entry at `index`.
  void attach_attribute(int block, std::size_t index) {
    blocks_[block].attributes.push_back(index);
  }
  /// Replace the uses of entry `i` by the params `text` names from `prefix` (only entries
  /// before `i`, as the loader saw them), keeping every `feeds` list in step.
  void set_uses(std::size_t i, const std::string& prefix, const std::string& text);
  /// The scope in which the blocks of `prefix` are made: the params of that scope (and, for an
  /// inline subsystem, of the enclosing ones, inner names first) with their current values,
  /// evaluating with `parser`. Linear in the number of those params.
  ExpressionScope block_scope(const std::string& prefix, ExpressionParser* parser) const;
  /// The scope of the params entry `i` uses: just those, with their current values.
  ExpressionScope uses_scope(std::size_t i, ExpressionParser* parser) const;
  /// Paths close to `path` (edit distance), then paths ending in the same last segment.
  std::vector<std::string> suggestions(const std::string& path, int max = 3) const;

  std::vector<FileRecord> files;  ///< every file read, in load order
  /// The include directories the load searched (LoadOptions::include_paths, then
  /// BLOCKSIM_PATH's existing entries, then the installed diagrams), canonical, in search order
  /// (engine::diagram_search_dirs).
  std::vector<std::string> include_dirs;
  /// The block plugins the load used (--plugin first, then <plugin> elements), in load order.
  std::vector<PluginRecord> plugins;
  /// The block types the load used when plugins added to the registry it was given (that one
  /// with the plugins' types); null when no plugin was loaded.
  std::shared_ptr<const Registry> registry;

 private:
  // The param `name` as seen from `prefix` (inline scopes look outward) among the entries
  // before `limit`, or -1.
  long resolve(const std::string& prefix, const std::string& name, std::size_t limit) const;
  // Calls `f(index)` for every param `text` names from `prefix` (before `limit`).
  template <class F>
  void for_each_use(const std::string& prefix, const std::string& text, std::size_t limit,
                    F&& f) const;
  void add_scope_values(const std::string& prefix, ExpressionScope& scope, int depth) const;

  std::vector<ParameterEntry> entries_;
  HashIndex index_;                                                       // entries_ by path
  std::unordered_map<std::string, std::pair<std::string, bool>> scopes_;  // parent, inherits
  std::unordered_map<std::string, std::vector<std::size_t>> scope_params_;  // prefix -> params
  std::unordered_map<std::string, std::vector<std::size_t>> pending_uses_;  // path -> uses
  std::vector<BlockSource> blocks_;
};

class Registry;   // engine/model/registry.h
struct ParamDoc;  // engine/model/registry.h

/// Fill attribute entry `e` of a block of type `block_type` from its `${}`-substituted text:
/// `expression`, the datasheet type and unit, and `value` (the evaluated, formatted number
/// unless the datasheet type is textual or the text does not evaluate). The loader and
/// engine/compiling/reinit.h both use it.
void evaluate_attribute(ParameterEntry& e, const std::string& block_type,
                        const std::string& substituted, const ExpressionScope& scope,
                        const Registry& registry);
/// The same with the attribute's datasheet entry `doc` (null when the type documents none)
/// and, when not null, `known`: the value scope.evaluate(substituted) gives (the loader has it
/// from the block's factory, engine/loading/attributes.h).
void evaluate_attribute(ParameterEntry& e, const ParamDoc* doc, const std::string& substituted,
                        const ExpressionScope& scope, const Value* known);

/// The `--set` overrides of one load, by path; the loader takes each where it applies and
/// reports the ones nothing took.
class PathOverrides {
 public:
  explicit PathOverrides(const std::vector<std::pair<std::string, std::string>>& sets);

  bool has(const std::string& path) const { return items_.count(path) > 0; }
  /// No overrides at all (the common case: the loader skips its per-block look-ups).
  bool empty() const { return items_.empty(); }
  /// The value for `path` (the last --set of it wins), marking it used.
  std::optional<std::string> take(const std::string& path);
  /// Every (name, value) whose path is `prefix` + name with no further dot, marking them used;
  /// `except` names are left alone.
  std::vector<std::pair<std::string, std::string>> take_children(
      const std::string& prefix, const std::vector<std::string>& except);
  /// Throws DiagramError (at `file`) for the first override nothing took: "--set: unknown
  /// parameter 'G3' (the diagram has no parameters); did you mean 'loop.G3'?".
  void check_all_used(const ParameterTable& table, const std::string& file) const;

 private:
  struct Item {
    std::string value;
    bool used = false;
  };
  std::map<std::string, Item> items_;
  std::vector<std::string> order_;  // first appearance, for the error order
};

}  // namespace engine
