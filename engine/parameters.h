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
/// The XML loader fills a ParameterTable while it flattens (engine/xml_loader.h) and leaves it
/// on the top Diagram; `blocksim params FILE` prints it, the run record stores it.

#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "engine/errors.h"

namespace engine {

/// A file read while loading: its path as opened and its SHA-256.
struct FileRecord {
  std::string path;
  std::string sha256;
};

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
};

class ParameterTable {
 public:
  /// Declare a scope instance: `prefix` "" for the top, "loop." below; `inherits` when it also
  /// sees its parent's params (inline subsystems).
  void add_scope(const std::string& prefix, const std::string& parent_prefix, bool inherits);
  /// Add an entry (a later entry with the same path replaces the earlier one).
  ParameterEntry& add(ParameterEntry entry);
  /// Record that the text of `user` (a path) uses the params it names, as seen from `prefix`.
  void note_uses(const std::string& prefix, const std::string& text, const std::string& user);

  const ParameterEntry* find(const std::string& path) const;
  const std::vector<ParameterEntry>& entries() const { return entries_; }
  /// Paths close to `path` (edit distance), then paths ending in the same last segment.
  std::vector<std::string> suggestions(const std::string& path, int max = 3) const;

  std::vector<FileRecord> files;  ///< every file read, in load order

 private:
  // The param `name` as seen from `prefix` (inline scopes look outward), or nullptr.
  ParameterEntry* resolve(const std::string& prefix, const std::string& name);

  std::vector<ParameterEntry> entries_;
  std::unordered_map<std::string, std::size_t> index_;
  std::unordered_map<std::string, std::pair<std::string, bool>> scopes_;  // parent, inherits
};

/// The `--set` overrides of one load, by path; the loader takes each where it applies and
/// reports the ones nothing took.
class PathOverrides {
 public:
  explicit PathOverrides(const std::vector<std::pair<std::string, std::string>>& sets);

  bool has(const std::string& path) const { return items_.count(path) > 0; }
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
