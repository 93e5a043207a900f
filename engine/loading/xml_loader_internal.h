#pragma once
/// The XML loader's parts (engine/loading/xml_loader.cpp drives them) and what they share: the
/// parsed sources, the checked attributes of an element, the overrides of a diagram's
/// <param>s, and the Loader with its state. Internal to the loader's sources
/// (engine/loading/xml_loader*.cpp); nothing else includes it.
///
///   xml_loader.cpp             load_diagram(), load_diagram_text(); the <diagram> root and its
///                              settings
///   xml_loader_source.cpp      a diagram file's bounded read, the include policy (roots,
///                              search directories), parsing, line numbers, attributes
///   xml_loader_params.cpp      <param> elements and their expressions, --set by path, the
///                              ParameterTable entries of block attributes
///   xml_loader_elements.cpp    <block>, <inport>, <outport>, <connect>, <log> and extra elements
///   xml_loader_subsystems.cpp  <subsystem>: inline, or a file found, checked and loaded

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <pugixml.hpp>

#include "engine/infra/suggest.h"
#include "engine/infra/text.h"
#include "engine/loading/attributes.h"
#include "engine/loading/expression.h"
#include "engine/loading/parameters.h"
#include "engine/loading/xml_loader.h"

namespace engine::loader_detail {

namespace fs = std::filesystem;
using Raw = Attributes::Raw;

using text::quote;

inline std::string listed(const std::vector<std::string>& v) {
  return text::list(v);
}

inline std::string tag_of(const pugi::xml_node& n) {
  return "<" + text::clip(n.name()) + ">";
}

inline bool blank(const std::string& s) {
  return text::is_blank(s);
}

/// Throws DiagramError with one diagnostic (xml_loader_source.cpp).
[[noreturn]] void fail(SourceLoc loc, std::string message, std::string hint = "",
                       std::string block = "", std::string block_type = "");

/// The text of a diagram file, at most kMaxFileBytes (xml_loader_source.cpp).
std::string read_diagram_file(const std::string& path, const SourceLoc& from);

// FNV-1a, 64 bit, over every file text in load order.
class ContentHash {
 public:
  void add(const std::string& text) {
    for (unsigned char c : text) mix(c);
    mix(0);  // file separator
  }
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
    return buf;
  }

 private:
  void mix(unsigned char c) {
    h_ ^= c;
    h_ *= 1099511628211ull;
  }
  std::uint64_t h_ = 14695981039346656037ull;
};

// ---- one parsed file ---------------------------------------------------------------------------

// An XML text, its tree, and the offset -> line mapping for messages.
struct Source {
  std::string path;  // as shown in messages
  std::string text;
  pugi::xml_document doc;
  std::vector<std::size_t> line_starts;

  Source(std::string p, std::string t) : path(std::move(p)), text(std::move(t)) {
    line_starts.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n')
        line_starts.push_back(i + 1);
  }

  SourceLoc at_offset(std::ptrdiff_t offset, bool with_column) const {
    SourceLoc loc{path, 0, 0};
    if (offset < 0)
      return loc;
    const auto it =
        std::upper_bound(line_starts.begin(), line_starts.end(), static_cast<std::size_t>(offset));
    const std::size_t line = static_cast<std::size_t>(it - line_starts.begin());
    loc.line = static_cast<int>(line);
    if (with_column)
      loc.column = static_cast<int>(offset - line_starts[line - 1]) + 1;
    return loc;
  }
  // file:line of an element (offset_debug points at its name).
  SourceLoc at(const pugi::xml_node& n) const { return at_offset(n.offset_debug(), false); }
};

// Attributes of a node in document order; a repeated name is an error (xml_loader_source.cpp).
Raw raw_attributes(const Source& src, const pugi::xml_node& node);

// The attributes of a structural element, checked against the names it accepts.
class NodeAttrs {
 public:
  NodeAttrs(const Source& src, const pugi::xml_node& node, const std::vector<std::string>& known)
      : src_(src), node_(node), raw_(raw_attributes(src, node)) {
    for (const auto& [name, value] : raw_) {
      if (std::find(known.begin(), known.end(), name) != known.end())
        continue;
      std::string msg = "unknown attribute " + quote(name) + " of " + tag_of(node) +
                        " (known: " + listed(known) + ")";
      const auto close = closest_names(name, known, 2, 1);
      if (!close.empty())
        msg += "; " + did_you_mean(close);
      fail(src.at(node), msg);
    }
  }

  std::optional<std::string> get(const std::string& name) const {
    for (const auto& [k, v] : raw_)
      if (k == name)
        return v;
    return std::nullopt;
  }
  std::string require(const std::string& name) const {
    const auto v = get(name);
    if (!v)
      fail(loc(), tag_of(node_) + " is missing required attribute " + quote(name));
    if (blank(*v))
      fail(loc(), "attribute " + quote(name) + " of " + tag_of(node_) + " is empty");
    return *v;
  }
  SourceLoc loc() const { return src_.at(node_); }

  // The same with every `${name}` substituted from `scope` (docs/xml-format.md: in any attribute).
  std::string require(const std::string& name, const ExpressionScope& scope) const {
    return substituted(name, require(name), scope);
  }
  std::optional<std::string> get(const std::string& name, const ExpressionScope& scope) const {
    const auto v = get(name);
    if (!v)
      return v;
    return substituted(name, *v, scope);
  }

 private:
  std::string substituted(const std::string& name, const std::string& value,
                          const ExpressionScope& scope) const {
    try {
      return scope.substitute(value);
    } catch (const ExpressionError& e) {
      fail(loc(), "attribute " + quote(name) + " of " + tag_of(node_) + ": " + e.what());
    }
  }

  const Source& src_;
  pugi::xml_node node_;
  Raw raw_;
};

// Leaf elements (param, block, connect, ...) take attributes only (xml_loader_source.cpp).
void expect_empty(const Source& src, const pugi::xml_node& node);

// ---- parameter overrides ------------------------------------------------------------------------

// Values replacing a diagram's <param>s: `--set` (text, evaluated where the param stands) or a
// subsystem element's attributes (already evaluated in the including scope).
struct Overrides {
  struct Item {
    std::string name;
    std::string text;
    std::optional<Value> value;
    std::string error;    // why `text` did not evaluate (fine if the param is a string)
    std::string written;  // `text` before `${}` substitution
  };
  std::string origin;  // "--set" or "subsystem 'k1' (file.xml)"
  SourceLoc loc;       // where the overrides were written
  std::string scope;   // prefix of the scope the items were evaluated in
  std::vector<Item> items;

  const Item* find(const std::string& name) const {
    const Item* found = nullptr;
    for (const auto& it : items)
      if (it.name == name)
        found = &it;  // the last one wins
    return found;
  }
};

// ---- the loader ---------------------------------------------------------------------------------

class Loader {
 public:
  Loader(const Registry& registry, const LoadOptions& options)
      : registry_(&registry), options_(options), paths_(options.overrides),
        table_(std::make_shared<ParameterTable>()) {}

  std::unique_ptr<Diagram> load_top(std::string text, const std::string& path);

 private:
  struct ChainEntry {
    std::string canonical, display;
  };

  // ---- source reading and include policy (xml_loader_source.cpp) -----------------------------
  static std::string canonical(const std::string& path);
  void set_roots(const std::string& top_path);
  bool allowed(const fs::path& canon) const;
  const Source& parse(std::string text, const std::string& path);
  void reserve_table(const pugi::xml_node& root);
  std::string locate(const Source& including, const std::string& file) const;
 public:
  // A data file a block of `including` names (DataFiles, engine/loading/attributes.h): found
  // as a subsystem file is, checked against the include policy, read whole (at most
  // kMaxDataFileBytes) and recorded in the table's files and the content hash. Throws
  // ParameterError(attribute, ...).
  DataFiles::File read_data_file(const Source& including, const std::string& attribute,
                                 const std::string& file);

 private:

  // ---- the <diagram> root (xml_loader.cpp) ---------------------------------------------------
  std::unique_ptr<Diagram> load_root(const Source& src, const Overrides& overrides,
                                     const std::string& prefix, bool top);
  void load_settings(const NodeAttrs& attrs, const ExpressionScope& scope, Diagram& d);

  // ---- parameters (xml_loader_params.cpp) ----------------------------------------------------
  void load_params(const Source& src, const pugi::xml_node& body, Diagram& d,
                   ExpressionScope& scope, const Overrides& overrides, const std::string& prefix);
  void note_substitutions(const std::string& prefix, const std::string& text);
  void apply_attribute_overrides(const SourceLoc& loc, const std::string& qid,
                                 const std::string& type, Raw& rest);
  void record_attributes(const SourceLoc& loc, const std::string& id, const std::string& qid,
                         const std::string& type, const Registry::Entry& reg, const Raw& written,
                         const Attributes& attrs, const ExpressionScope& scope,
                         const std::string& prefix);

  // ---- elements (xml_loader_elements.cpp) ----------------------------------------------------
  void load_elements(const Source& src, const pugi::xml_node& body, Diagram& d,
                     const ExpressionScope& scope, const std::string& prefix);
  [[noreturn]] void unknown_element(const Source& src, const pugi::xml_node& n) const;
  void load_block(const Source& src, const pugi::xml_node& n, Diagram& d,
                  const ExpressionScope& scope, const std::string& prefix);
  [[noreturn]] void missing_and_unknown(const SourceLoc& loc, const std::string& missing_msg,
                                        const std::string& hint, const Attributes& attrs,
                                        const std::string& missing, const std::string& qid,
                                        const std::string& type) const;

  // ---- subsystems (xml_loader_subsystems.cpp) ------------------------------------------------
  void load_subsystem(const Source& src, const pugi::xml_node& n, Diagram& d,
                      const ExpressionScope& scope, const std::string& prefix);
  SubsystemCondition read_condition(const SourceLoc& loc, const std::string& id,
                                    const std::map<std::string, std::string>& attrs,
                                    const ExpressionScope& scope, const std::string& prefix);
  std::unique_ptr<Diagram> load_file(const Source& including, const std::string& file,
                                     const SourceLoc& from, Overrides& overrides,
                                     const std::string& prefix);

  // ---- block plugins (xml_loader_subsystems.cpp) --------------------------------------------
  // <plugin file=...>: found as a subsystem file is, under the include policy, then loaded.
  void load_plugin_element(const Source& src, const pugi::xml_node& n,
                           const ExpressionScope& scope, const std::string& prefix);
  // The plugin at `path` (`file` as written, asked for at `from`) loaded, its types added to
  // this load's registry (a copy of the one given, made on the first plugin), recorded in the
  // table and the content hash.
  void use_plugin(const SourceLoc& from, const std::string& file, const std::string& path);

  const Registry* registry_;              // the given registry, or own_registry_
  std::shared_ptr<Registry> own_registry_;  // the given one with this load's plugins' types
  ExpressionParser parser_;  // evaluates every expression of this load (engine/loading/expression.h)
  const LoadOptions& options_;
  ContentHash hash_;
  PathOverrides paths_;                    // --set by dotted path (engine/loading/parameters.h)
  std::shared_ptr<ParameterTable> table_;  // filled while loading, left on the top Diagram
  std::set<std::string> set_by_cli_;       // attribute paths --set replaced or added
  std::string top_path_;
  std::vector<std::unique_ptr<Source>> sources_;  // kept alive for the whole load
  std::vector<ChainEntry> chain_;                 // files being loaded, for include cycles
  std::vector<std::string> roots_;   // directories includes may read (canonical)
  std::vector<std::string> search_;  // include directories searched (canonical), in order
  int depth_ = 0;                    // subsystem levels below the top diagram being loaded
};

}  // namespace engine::loader_detail
