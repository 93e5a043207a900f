#include "engine/loading/xml_loader.h"
#include "engine/loading/create_block.h"
#include "engine/infra/suggest.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <unordered_map>

#include <pugixml.hpp>

#include "engine/loading/attributes.h"
#include "engine/loading/expression.h"
#include "engine/infra/huge_pages.h"
#include "engine/loading/parameters.h"
#include "engine/infra/sha256.h"
#include "engine/infra/text.h"

namespace engine {

namespace {

namespace fs = std::filesystem;
using Raw = Attributes::Raw;

// ---- vocabulary of the format ----------------------------------------------------------------

const std::vector<std::string> kElements = {"param",   "block",   "subsystem", "inport",
                                            "outport", "connect", "log"};
const std::vector<std::string> kSettings = {"t_end", "output_step", "solver", "rtol",
                                            "atol",  "max_step",    "step",
                                            "restart", "linear_solver"};
const std::vector<std::string> kMetadata = {"figure", "title", "description"};

using text::quote;

std::string listed(const std::vector<std::string>& v) {
  return text::list(v);
}

std::string tag_of(const pugi::xml_node& n) {
  return "<" + text::clip(n.name()) + ">";
}

bool blank(const std::string& s) {
  return text::is_blank(s);
}

[[noreturn]] void fail(SourceLoc loc, std::string message, std::string hint = "",
                       std::string block = "", std::string block_type = "") {
  Diagnostic d;
  d.loc = std::move(loc);
  d.message = std::move(message);
  d.hint = std::move(hint);
  d.block = std::move(block);
  d.block_type = std::move(block_type);
  throw DiagramError(std::move(d));
}

std::string mib(long long bytes) {
  return std::to_string(bytes / (1024 * 1024)) + " MiB";
}

// The text of a diagram file: a regular file of at most kMaxFileBytes. `from` is where it is
// included (the subsystem element; unknown for the top file). Checked before opening, so a
// FIFO or device is never opened, and read with a bound, so a file growing meanwhile cannot
// exceed the limit.
std::string read_diagram_file(const std::string& path, const SourceLoc& from) {
  auto refuse = [&](std::string msg, std::string hint = "") {
    fail(from, std::move(msg), std::move(hint));
  };
  if (path.empty())
    refuse("empty file name");
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st))
    refuse("cannot open " + quote(path) + ": no such file");
  if (fs::is_directory(st))
    refuse(quote(path) + " is a directory, not a diagram file");
  if (!fs::is_regular_file(st))
    refuse(quote(path) + " is not a regular file", "a diagram is read from a regular XML file");
  const auto size = fs::file_size(path, ec);
  const std::string too_big = quote(path) + " is larger than the " + mib(kMaxFileBytes) +
                              " a diagram file may have";
  if (!ec && size > static_cast<std::uintmax_t>(kMaxFileBytes))
    refuse(too_big + " (" + std::to_string(size) + " bytes)");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    refuse("cannot open " + quote(path));
  std::string text;
  if (!ec)
    text.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > static_cast<std::size_t>(kMaxFileBytes))
      refuse(too_big);
  }
  if (in.bad())
    refuse("cannot read " + quote(path));
  return text;
}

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

// Attributes of a node in document order; a repeated name is an error.
Raw raw_attributes(const Source& src, const pugi::xml_node& node) {
  Raw raw;
  std::size_t n = 0;
  for (pugi::xml_attribute a = node.first_attribute(); a; a = a.next_attribute()) ++n;
  raw.reserve(n);
  for (const pugi::xml_attribute& a : node.attributes()) {
    for (const auto& kv : raw)
      if (kv.first == a.name())
        fail(src.at(node), "duplicate attribute " + quote(a.name()) + " of " + tag_of(node));
    raw.emplace_back(a.name(), a.value());
  }
  return raw;
}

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

  // The same with every `${name}` substituted from `scope` (README: in any attribute).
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

// `s` with CR, LF and tab shown as \r, \n, \t, so a message stays on its lines.
std::string visible(const std::string& s) {
  std::string out;
  for (char c : text::clip(s)) {
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      out += c;
    }
  }
  return out;
}

// A CSV column name must need no quoting (RFC 4180): no ',', '"', CR or LF.
void check_column_name(const std::string& name, const SourceLoc& loc) {
  const auto bad = name.find_first_of(",\"\r\n");
  if (bad == std::string::npos)
    return;
  const char c = name[bad];
  const std::string what = c == ','    ? "a comma"
                           : c == '"'  ? "a double quote"
                           : c == '\r' ? "a CR"
                                       : "a line break";
  fail(loc, "log name '" + visible(name) + "' contains " + what,
       "a CSV column name may not contain ',', '\"', CR or LF; choose another name");
}

// Leaf elements (param, block, connect, ...) take attributes only.
void expect_empty(const Source& src, const pugi::xml_node& node) {
  for (const pugi::xml_node& c : node.children()) {
    if (c.type() == pugi::node_element)
      fail(src.at(c), "unexpected element " + tag_of(c) + " inside " + tag_of(node),
           tag_of(node) + " takes attributes only");
    if ((c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) && !blank(c.value()))
      fail(src.at(node), "unexpected text inside " + tag_of(node),
           tag_of(node) + " takes attributes only");
  }
}

ExtraElement to_extra(const Source& src, const pugi::xml_node& node, int depth = 0) {
  if (depth > kMaxNesting)
    fail(src.at(node), tag_of(node) + ": elements nested deeper than " +
                           std::to_string(kMaxNesting));
  ExtraElement e;
  e.tag = node.name();
  e.attributes = raw_attributes(src, node);
  e.loc = src.at(node);
  for (const pugi::xml_node& c : node.children())
    if (c.type() == pugi::node_element)
      e.children.push_back(to_extra(src, c, depth + 1));
  return e;
}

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
      : registry_(registry), options_(options), paths_(options.overrides),
        table_(std::make_shared<ParameterTable>()) {}

  std::unique_ptr<Diagram> load_top(std::string text, const std::string& path) {
    set_roots(path);
    table_->include_dirs = search_;  // the run record lists them (engine/output/run_record.h)
    Overrides set;
    set.origin = "--set";
    set.loc = SourceLoc{path, 0, 0};
    // --set values are taken by path where each parameter or attribute is loaded (paths_).
    top_path_ = path;
    table_->add_scope("", "", false);
    const Source& src = parse(std::move(text), path);
    chain_.push_back({path.empty() ? "" : canonical(path), path});
    auto d = load_root(src, set, "", /*top=*/true);
    chain_.pop_back();
    paths_.check_all_used(*table_, path);
    d->source_hash = hash_.hex();
    d->parameters = table_;
    return d;
  }

 private:
  struct ChainEntry {
    std::string canonical, display;
  };

  static std::string canonical(const std::string& path) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::path(path.empty() ? "." : path), ec);
    return ec ? fs::absolute(path).lexically_normal().string() : p.string();
  }

  // The directories includes may read: the top file's directory tree, then
  // LoadOptions::include_paths, then BLOCKSIM_PATH (all canonical).
  void set_roots(const std::string& top_path) {
    const fs::path parent = fs::path(top_path).parent_path();
    roots_.push_back(canonical(parent.empty() ? "." : parent.string()));
    for (const auto& dir : options_.include_paths) {
      std::error_code ec;
      if (dir.empty() || !fs::is_directory(dir, ec))
        fail(SourceLoc{}, "include path " + quote(dir) + " is not a directory");
      search_.push_back(canonical(dir));
    }
    if (options_.use_blocksim_path) {
      if (const char* env = std::getenv("BLOCKSIM_PATH")) {
        const std::string all = env;
        std::size_t b = 0;
        while (b <= all.size()) {
          std::size_t e = all.find(':', b);
          if (e == std::string::npos)
            e = all.size();
          const std::string dir = all.substr(b, e - b);
          std::error_code ec;
          if (!dir.empty() && fs::is_directory(dir, ec))
            search_.push_back(canonical(dir));
          b = e + 1;
        }
      }
    }
    roots_.insert(roots_.end(), search_.begin(), search_.end());
  }

  bool allowed(const fs::path& canon) const {
    for (const auto& root : roots_) {
      const fs::path r(root);
      auto [ri, ci] = std::mismatch(r.begin(), r.end(), canon.begin(), canon.end());
      if (ri == r.end() || (std::next(ri) == r.end() && ri->empty()))
        return true;  // `canon` is `root` or below it
    }
    return false;
  }

  const Source& parse(std::string text, const std::string& path) {
    hash_.add(text);
    table_->files.push_back({path, sha256_hex(text)});
    sources_.push_back(std::make_unique<Source>(path, std::move(text)));
    Source& src = *sources_.back();
    // In place: the text is not needed after parsing (line_starts holds what messages need).
    const pugi::xml_parse_result r = src.doc.load_buffer_inplace(
        src.text.data(), src.text.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!r)
      fail(src.at_offset(r.offset, true), std::string("malformed XML: ") + r.description());
    int roots = 0;
    for (const pugi::xml_node& n : src.doc.children()) {
      if (n.type() != pugi::node_element)
        continue;
      if (++roots > 1)
        fail(src.at(n), "more than one root element (" + tag_of(n) + ")");
      if (std::string(n.name()) != "diagram")
        fail(src.at(n), "root element must be <diagram>, got " + tag_of(n));
    }
    if (roots == 0)
      fail(SourceLoc{path, 0, 0}, "no <diagram> element");
    reserve_table(src.doc.document_element());
    return src;
  }

  // Room in the ParameterTable for what `root` adds: an entry per <param> and per block
  // attribute, a record per <block> (counted first, so 100k entries are not copied as the
  // table grows). Linear in the elements of the file.
  void reserve_table(const pugi::xml_node& root) {
    std::size_t entries = 0, blocks = 0;
    for (pugi::xml_node n = root.first_child(); n && n != root;) {
      if (n.type() == pugi::node_element) {
        const char* name = n.name();
        if (std::strcmp(name, "block") == 0) {
          ++blocks;
          for (pugi::xml_attribute a = n.first_attribute(); a; a = a.next_attribute())
            entries += std::strcmp(a.name(), "id") != 0 && std::strcmp(a.name(), "type") != 0;
        } else if (std::strcmp(name, "param") == 0) {
          ++entries;
        }
      }
      if (n.first_child()) {
        n = n.first_child();
        continue;
      }
      while (n != root && !n.next_sibling()) n = n.parent();
      if (n != root)
        n = n.next_sibling();
    }
    table_->reserve(entries, blocks);
  }

  // A <diagram> root: of the top file (`top`) or of a subsystem file.
  std::unique_ptr<Diagram> load_root(const Source& src, const Overrides& overrides,
                                     const std::string& prefix, bool top) {
    const pugi::xml_node root = src.doc.document_element();
    std::vector<std::string> known{"name"};
    known.insert(known.end(), kSettings.begin(), kSettings.end());
    known.insert(known.end(), kMetadata.begin(), kMetadata.end());
    const NodeAttrs attrs(src, root, known);

    const std::string stem = fs::path(src.path).stem().string();
    auto d = std::make_unique<Diagram>(attrs.get("name").value_or(stem.empty() ? "diagram" : stem));
    d->set_file(src.path);
    d->set_loc(src.at(root));
    for (const auto& key : kMetadata)
      if (auto v = attrs.get(key))
        d->attributes[key] = *v;

    ExpressionScope scope(&parser_);  // one parser for the whole load
    load_params(src, root, *d, scope, overrides, prefix);
    if (top)
      load_settings(attrs, scope, *d);  // subsystem files' settings are ignored
    load_elements(src, root, *d, scope, prefix);
    return d;
  }

  void load_settings(const NodeAttrs& attrs, const ExpressionScope& scope, Diagram& d) {
    auto number = [&](const char* key, std::optional<double>& out) {
      const auto text = attrs.get(key);
      if (!text)
        return;
      table_->note_structure("", *text, /*setting=*/true);  // a change reloads (engine/compiling/reinit.h)
      try {
        out = scope.evaluate_scalar(*text);
      } catch (const ExpressionError& e) {
        fail(attrs.loc(), std::string("attribute '") + key + "' of <diagram>: " + e.what());
      }
    };
    d.settings.loc = attrs.loc();
    number("t_end", d.settings.t_end);
    number("output_step", d.settings.output_step);
    number("rtol", d.settings.rtol);
    number("atol", d.settings.atol);
    number("max_step", d.settings.max_step);
    number("step", d.settings.step);
    if (auto s = attrs.get("solver"))
      d.settings.solver = *s;
    if (auto s = attrs.get("restart"))
      d.settings.restart = *s;
    if (auto s = attrs.get("linear_solver"))
      d.settings.linear_solver = *s;
  }

  // Every <param> child of `body`, in order, with overrides applied.
  void load_params(const Source& src, const pugi::xml_node& body, Diagram& d,
                   ExpressionScope& scope, const Overrides& overrides, const std::string& prefix) {
    struct Param {
      std::string name, value;
      SourceLoc loc;
      bool is_string = false;
      std::string unit;
    };
    std::vector<Param> params;
    std::unordered_map<std::string, int> first_line;  // name -> line, for duplicates
    for (const pugi::xml_node& n : body.children("param")) {
      static const std::vector<std::string> kParamAttrs = {"name", "value", "type", "unit",
                                                           "description"};
      const NodeAttrs a(src, n, kParamAttrs);
      expect_empty(src, n);
      Param p{a.require("name"), a.require("value"), a.loc(), false, ""};
      const std::string type = a.get("type").value_or("number");
      if (type != "number" && type != "string")
        fail(p.loc, "parameter " + quote(p.name) + ": type must be 'number' or 'string', got " +
                        quote(type));
      p.is_string = type == "string";
      p.unit = a.get("unit").value_or("");
      if (!is_identifier(p.name))
        fail(p.loc, "parameter name " + quote(p.name) + " is not an identifier",
             "use letters, digits and '_', not starting with a digit");
      if (const auto [it, fresh] = first_line.emplace(p.name, p.loc.line); !fresh)
        fail(p.loc, "duplicate parameter " + quote(p.name) + " (first at line " +
                        std::to_string(it->second) + ")");
      params.push_back(std::move(p));
    }

    std::vector<std::string> names;
    for (const auto& p : params) names.push_back(p.name);
    for (const auto& item : overrides.items) {
      if (first_line.count(item.name))
        continue;
      std::string msg = overrides.origin + ": unknown parameter " + quote(item.name) +
                        (names.empty() ? " (the diagram has no parameters)"
                                       : " (parameters: " + listed(names) + ")");
      const auto close = closest_names(item.name, names, 2, 1);
      if (!close.empty())
        msg += "; " + did_you_mean(close);
      fail(overrides.loc, msg);
    }

    for (const auto& p : params) {
      // `--set prefix.name=V` (engine/loading/parameters.h) beats the subsystem element's attribute.
      std::optional<Overrides::Item> cli;
      if (auto text = paths_.take(prefix + p.name))
        cli = Overrides::Item{p.name, *text, {}, {}, *text};
      const Overrides::Item* o = cli ? &*cli : overrides.find(p.name);
      const std::string origin = cli ? "--set" : overrides.origin;
      const SourceLoc origin_loc = cli ? SourceLoc{top_path_, 0, 0} : overrides.loc;
      ParamRecord rec{p.name, o ? o->text : p.value, ""};
      ParameterEntry entry;
      entry.path = prefix + p.name;
      entry.type = p.is_string ? "string" : "number";
      entry.unit = p.unit;
      entry.defined = p.loc;
      entry.origin = cli ? "--set" : (o ? "subsystem" : "file");
      if (o)
        entry.set_at = origin_loc;
      entry.expression = rec.expression;
      entry.source = o ? o->written : p.value;
      entry.scope = cli || !o ? prefix : overrides.scope;
      if (!o)
        table_->note_uses(prefix, p.value, entry.path);
      if (p.is_string) {  // text as written (or as overridden), `${...}` substituted
        try {
          rec.value = o ? o->text : scope.substitute(p.value);
        } catch (const ExpressionError& e) {
          fail(p.loc, "parameter " + quote(p.name) + ": " + e.what());
        }
        scope.set_string(p.name, rec.value);
        entry.value = rec.value;
        entry.eval = cli ? ParameterEntry::Eval::kText : ParameterEntry::Eval::kSubstitutedText;
        table_->add(std::move(entry));
        d.params.push_back(std::move(rec));
        continue;
      }
      if (o && !o->value && !o->error.empty())
        fail(origin_loc, origin + ": attribute " + quote(p.name) + ": " + o->error);
      Value v;
      if (o && o->value) {
        v = *o->value;
      } else {
        try {
          v = scope.evaluate(rec.expression);
        } catch (const ExpressionError& e) {
          const std::string via =
              o ? " (" + origin + " " + (cli ? prefix : "") + p.name + "=" + o->text + ")" : "";
          fail(p.loc, "parameter " + quote(p.name) + text::clip(via) + ": " + e.what());
        }
      }
      rec.value = format_value(v);
      if (cli)  // a --set value is an expression over the params before it
        table_->note_uses(prefix, o->text, entry.path);
      entry.value = rec.value;
      entry.eval = o && !cli ? ParameterEntry::Eval::kSubstitutedNumber
                             : ParameterEntry::Eval::kNumber;
      entry.number = v;
      table_->add(std::move(entry));
      scope.set(p.name, std::move(v));
      d.params.push_back(std::move(rec));
    }
  }

  // Every non-<param> child of `body` in document order.
  void load_elements(const Source& src, const pugi::xml_node& body, Diagram& d,
                     const ExpressionScope& scope, const std::string& prefix) {
    std::size_t blocks = 0, connections = 0;
    for (const pugi::xml_node& n : body.children()) {
      if (n.type() != pugi::node_element)
        continue;
      const char* name = n.name();
      blocks += std::strcmp(name, "block") == 0;
      connections += std::strcmp(name, "connect") == 0;
    }
    d.reserve(blocks, connections);
    for (const pugi::xml_node& n : body.children()) {
      if (n.type() == pugi::node_pcdata || n.type() == pugi::node_cdata) {
        if (!blank(n.value()))
          fail(src.at(body), "unexpected text inside " + tag_of(body),
               "only elements belong here; use <!-- --> for comments");
        continue;
      }
      if (n.type() != pugi::node_element)
        continue;
      const std::string tag = n.name();
      if (tag == "param")
        continue;  // done by load_params
      if (tag == "inport" || tag == "outport" || tag == "connect" || tag == "log")
        for (const pugi::xml_attribute& at : n.attributes())
          note_substitutions(prefix, at.value());  // `${}` in an address: a change compiles
      if (tag == "block") {
        load_block(src, n, d, scope, prefix);
      } else if (tag == "subsystem") {
        load_subsystem(src, n, d, scope, prefix);
      } else if (tag == "inport") {
        static const std::vector<std::string> kInportAttrs = {"name"};
        const NodeAttrs a(src, n, kInportAttrs);
        expect_empty(src, n);
        d.add_inport(a.require("name", scope), a.loc());
      } else if (tag == "outport") {
        static const std::vector<std::string> kOutportAttrs = {"name", "from"};
        const NodeAttrs a(src, n, kOutportAttrs);
        expect_empty(src, n);
        d.add_outport(a.require("name", scope), a.require("from", scope), a.loc());
      } else if (tag == "connect") {
        static const std::vector<std::string> kConnectAttrs = {"from", "to"};
        const NodeAttrs a(src, n, kConnectAttrs);
        expect_empty(src, n);
        d.connect(a.require("from", scope), a.require("to", scope), a.loc());
      } else if (tag == "log") {
        static const std::vector<std::string> kLogAttrs = {"signal", "name", "state"};
        const NodeAttrs a(src, n, kLogAttrs);
        expect_empty(src, n);
        if (a.get("state") && a.get("signal"))
          fail(a.loc(), "<log> takes signal= or state=, not both");
        if (a.get("state")) {
          d.log_state(prefix + a.require("state", scope), a.get("name", scope).value_or(""), a.loc());
        } else {
          const std::string signal = a.require("signal", scope);
          const std::string name = a.get("name", scope).value_or("");
          check_column_name(name.empty() ? signal : name, a.loc());
          d.log(signal, name, a.loc());
        }
      } else if (options_.extra_tags.count(tag)) {
        d.extras.push_back(to_extra(src, n));
      } else {
        unknown_element(src, n);
      }
    }
  }

  // The params named by the `${name}`s of `text` are used by the structure (engine/compiling/reinit.h).
  void note_substitutions(const std::string& prefix, const std::string& text) {
    for (std::size_t open = text.find("${"); open != std::string::npos;
         open = text.find("${", open + 2)) {
      const std::size_t close = text.find('}', open + 2);
      if (close == std::string::npos)
        return;  // substitute() reports it
      table_->note_structure(prefix, text.substr(open + 2, close - open - 2));
    }
  }

  [[noreturn]] void unknown_element(const Source& src, const pugi::xml_node& n) const {
    std::vector<std::string> known = kElements;
    known.insert(known.end(), options_.extra_tags.begin(), options_.extra_tags.end());
    std::string msg = "unknown element <" + text::clip(n.name()) + "> (known: " + listed(known) + ")";
    const auto close = closest_names(n.name(), known, 2, 1);
    if (!close.empty())
      msg += "; did you mean <" + close.front() + ">?";
    fail(src.at(n), msg);
  }

  void load_block(const Source& src, const pugi::xml_node& n, Diagram& d,
                  const ExpressionScope& scope, const std::string& prefix) {
    expect_empty(src, n);
    const SourceLoc loc = src.at(n);
    std::string id, type;
    Raw rest;  // the attributes but id and type, as raw_attributes() reads them
    std::size_t count = 0;
    for (pugi::xml_attribute a = n.first_attribute(); a; a = a.next_attribute()) ++count;
    rest.reserve(count);
    for (pugi::xml_attribute a = n.first_attribute(); a; a = a.next_attribute()) {
      for (pugi::xml_attribute b = n.first_attribute(); b != a; b = b.next_attribute())
        if (std::strcmp(a.name(), b.name()) == 0)
          fail(src.at(n), "duplicate attribute " + quote(a.name()) + " of " + tag_of(n));
      if (std::strcmp(a.name(), "id") == 0) {
        id = a.value();
      } else if (std::strcmp(a.name(), "type") == 0) {
        type = a.value();
      } else {
        rest.emplace_back(a.name(), a.value());
      }
    }
    if (!id.empty() && !paths_.empty())  // `--set qid.attr=V` replaces or adds an attribute
      apply_attribute_overrides(loc, prefix + id, type, rest);
    // The texts as written, kept apart only when some `${}` changes them.
    const bool substitutes = std::any_of(rest.begin(), rest.end(), [](const auto& kv) {
      return kv.second.find("${") != std::string::npos;
    });
    Raw written;
    if (substitutes)
      written = rest;
    note_substitutions(prefix, type);  // `${}` in a type: a change compiles
    try {  // `${name}` refers to string (or numeric) parameters, in every attribute
      if (type.find("${") != std::string::npos)
        type = scope.substitute(type);
      if (substitutes)
        for (auto& kv : rest) kv.second = scope.substitute(kv.second);
    } catch (const ExpressionError& e) {
      fail(loc, e.what(), "", prefix + id, type);
    }
    if (id.empty())
      fail(loc, "<block> is missing required attribute 'id'", "", "", type);
    const std::string qid = prefix + id;
    if (type.empty())
      fail(loc, "<block> is missing required attribute 'type'", "", qid);
    const Registry::Entry* entry = registry_.find(type);
    if (!entry) {
      const auto close = registry_.suggestions(type);
      fail(loc,
           "unknown block type " + quote(type) +
               (close.empty() ? "" : " (" + did_you_mean(close) + ")"),
           "`blocksim blocks` lists the registered types", qid);
    }

    Attributes attrs(id, type, std::move(rest), scope);  // its texts are recorded below
    std::unique_ptr<Block> block;
    try {
      block = create_block(registry_, type, id, attrs);
      attrs.finish();
    } catch (const DiagramError&) {
      throw;
    } catch (const ParameterError& e) {
      std::string msg = e.what();
      if (msg.find(quote(e.parameter())) == std::string::npos && !e.parameter().empty())
        msg = "attribute " + quote(e.parameter()) + ": " + msg;
      const bool unknown = msg.rfind("unknown attribute", 0) == 0;
      const std::string hint = "`blocksim blocks " + type + "` lists its parameters";
      if (!unknown && msg.rfind("missing required attribute", 0) == 0)
        missing_and_unknown(loc, msg, hint, attrs, e.parameter(), qid, type);
      fail(loc, msg, unknown ? hint : "", qid, type);
    } catch (const std::exception& e) {  // ExpressionError, std::invalid_argument, ...
      fail(loc, e.what(), "", qid, type);
    }
    record_attributes(loc, id, qid, type, *entry, substitutes ? written : attrs.all(), attrs, scope,
                      prefix);
    d.add_block(std::move(block), loc);
  }

  // `--set qid.attr=V` for block `qid`: V replaces the written attribute or adds it; an
  // attribute the block type does not document is an unknown path.
  void apply_attribute_overrides(const SourceLoc& loc, const std::string& qid,
                                 const std::string& type, Raw& rest) {
    for (auto& [name, value] : paths_.take_children(qid + ".", {"id", "type"})) {
      set_by_cli_.insert(qid + "." + name);
      bool found = false;
      for (auto& kv : rest)
        if (kv.first == name) {
          kv.second = value;
          found = true;
        }
      if (found)
        continue;
      std::vector<std::string> known;
      if (const Registry::Entry* e = registry_.find(type))
        for (const auto& pd : e->doc.params) known.push_back(pd.name);
      if (std::find(known.begin(), known.end(), name) == known.end()) {
        std::string msg = "--set: unknown parameter " + quote(qid + "." + name) + ": block " +
                          quote(qid) + " (" + type + ") has no attribute " + quote(name);
        if (!known.empty())
          msg += " (known: " + listed(known) + ")";
        const auto close = closest_names(name, known, 2, 3);
        std::vector<std::string> paths;
        for (const auto& c : close) paths.push_back(qid + "." + c);
        if (!paths.empty())
          msg += "; " + did_you_mean(paths);
        fail(loc, msg, "`blocksim params FILE` lists every settable parameter by its path", qid,
             type);
      }
      rest.emplace_back(name, value);
    }
  }

  // One ParameterTable entry per attribute of a loaded block (its resolved value; a value the
  // factory evaluated is taken from `attrs`, not evaluated again).
  void record_attributes(const SourceLoc& loc, const std::string& id, const std::string& qid,
                         const std::string& type, const Registry::Entry& reg, const Raw& written,
                         const Attributes& attrs, const ExpressionScope& scope,
                         const std::string& prefix) {
    const Raw& substituted = attrs.all();
    const int block = table_->add_block({qid, id, type, prefix, {}});
    for (std::size_t i = 0; i < substituted.size(); ++i) {
      const auto& [name, text] = substituted[i];
      ParameterEntry e;
      e.path.reserve(qid.size() + 1 + name.size());
      e.path.append(qid).append(1, '.').append(name);
      e.kind = ParameterEntry::Kind::kAttribute;
      e.defined = loc;
      e.eval = ParameterEntry::Eval::kAttribute;
      e.source = written[i].second;
      e.scope = prefix;
      e.block = block;
      const bool cli = !set_by_cli_.empty() && set_by_cli_.count(e.path) > 0;
      e.origin = cli ? "--set" : "file";
      if (cli)
        e.set_at = SourceLoc{top_path_, 0, 0};
      const ParamDoc* doc = nullptr;  // the last one of that name, as evaluate_attribute finds
      for (const auto& pd : reg.doc.params)
        if (pd.name == name)
          doc = &pd;
      evaluate_attribute(e, doc, text, scope, attrs.evaluated(name));
      table_->note_uses(prefix, written[i].second, e);
      table_->attach_attribute(block, table_->add_index(std::move(e)));
    }
  }

  // The factory stopped at a missing required attribute; an attribute it never read may be
  // that one misspelt (`<block type="Gain" gian="2"/>`): report the missing one and every
  // unknown one (checked against the type's documented parameters), with suggestions.
  [[noreturn]] void missing_and_unknown(const SourceLoc& loc, const std::string& missing_msg,
                                        const std::string& hint, const Attributes& attrs,
                                        const std::string& missing, const std::string& qid,
                                        const std::string& type) const {
    std::vector<std::string> known = attrs.asked();
    if (const Registry::Entry* e = registry_.find(type))
      for (const auto& p : e->doc.params)
        if (std::find(known.begin(), known.end(), p.name) == known.end())
          known.push_back(p.name);
    std::vector<Diagnostic> ds;
    auto add = [&](std::string msg, std::string h) {
      Diagnostic d;
      d.loc = loc;
      d.block = qid;
      d.block_type = type;
      d.message = std::move(msg);
      d.hint = std::move(h);
      ds.push_back(std::move(d));
    };
    add(missing_msg, "");
    std::vector<std::string> unknown;
    for (const auto& name : attrs.unread())
      if (std::find(known.begin(), known.end(), name) == known.end())
        unknown.push_back(name);
    for (const auto& name : unknown) {
      std::string msg = "unknown attribute " + quote(name) +
                        (known.empty() ? "" : " (known: " + listed(known) + ")");
      auto close = closest_names(name, known, 2, 1);
      if (close.empty() && unknown.size() == 1 && !missing.empty())
        close = {missing};  // the one unknown attribute is likely the missing one misspelt
      if (!close.empty())
        msg += "; " + did_you_mean(close);
      add(msg, hint);
    }
    if (ds.size() == 1)
      ds.front().hint = hint;
    throw DiagramError(std::move(ds));
  }

  void load_subsystem(const Source& src, const pugi::xml_node& n, Diagram& d,
                      const ExpressionScope& scope, const std::string& prefix) {
    const SourceLoc loc = src.at(n);
    std::string id;
    std::optional<std::string> file;
    Overrides overrides;
    overrides.loc = loc;
    for (auto& [k, v] : raw_attributes(src, n)) {
      if (k == "id") {
        id = v;
      } else if (k == "file") {
        file = v;
      } else {
        overrides.items.push_back({k, v, {}, {}, v});
      }
    }
    if (id.empty())
      fail(loc, "<subsystem> is missing required attribute 'id'");
    // Checked before recursing: the loader's stack stays bounded whatever the input.
    if (depth_ >= kMaxNesting)
      fail(loc, "subsystems nested deeper than " + std::to_string(kMaxNesting) + " (at " +
                    quote(id) + ")",
           "the loader allows " + std::to_string(kMaxNesting) +
               " levels of <subsystem> below the top diagram");
    if (file) {
      note_substitutions(prefix, *file);  // `${}` in a file name: a change compiles
      try {
        file = scope.substitute(*file);
      } catch (const ExpressionError& e) {
        fail(loc, "subsystem " + quote(id) + ": attribute 'file': " + e.what());
      }
      if (blank(*file))
        fail(loc, "subsystem " + quote(id) + ": attribute 'file' is empty",
             "give the diagram file to include (relative to this file), or write the subsystem "
             "inline");
    }
    overrides.origin = "subsystem " + quote(id);
    overrides.scope = prefix;
    const std::string inner_prefix = prefix + id + ".";
    table_->add_scope(inner_prefix, prefix, /*inherits=*/!file);
    for (auto& item : overrides.items) {
      if (!paths_.has(inner_prefix + item.name))  // else --set replaces it
        table_->note_uses(prefix, item.text, inner_prefix + item.name);
      // Substituted and evaluated here, in the including scope; a string parameter of the
      // subsystem takes the substituted text instead of the value.
      try {
        item.text = scope.substitute(item.text);
        item.value = scope.evaluate(item.text);
      } catch (const ExpressionError& e) {
        item.error = e.what();
      }
    }

    std::unique_ptr<Diagram> child;
    if (file) {
      for (const pugi::xml_node& c : n.children())
        if (c.type() == pugi::node_element)
          fail(src.at(c), "subsystem " + quote(id) + " has both file= and child elements",
               "use either file=\"...\" or inline content");
      ++depth_;
      child = load_file(src, *file, loc, overrides, inner_prefix);
      --depth_;
    } else {
      child = std::make_unique<Diagram>(id);
      child->set_file(src.path);
      child->set_loc(loc);
      ExpressionScope inner = scope;  // inline subsystems see the enclosing parameters
      load_params(src, n, *child, inner, overrides, inner_prefix);
      ++depth_;
      load_elements(src, n, *child, inner, inner_prefix);
      --depth_;
    }
    d.add_subsystem(id, std::move(child), loc);
  }

  // Where `file` (as written in a subsystem of `including`) is: beside the including file,
  // else in the first include directory that has it. "" when nowhere.
  std::string locate(const Source& including, const std::string& file) const {
    const fs::path f(file);
    const fs::path beside = (fs::path(including.path).parent_path() / f).lexically_normal();
    std::error_code ec;
    if (f.is_absolute() || fs::exists(beside, ec))
      return beside.string();
    for (const auto& dir : search_) {
      const fs::path p = (fs::path(dir) / f).lexically_normal();
      if (fs::exists(p, ec))
        return p.string();
    }
    return "";
  }

  std::unique_ptr<Diagram> load_file(const Source& including, const std::string& file,
                                     const SourceLoc& from, Overrides& overrides,
                                     const std::string& prefix) {
    std::string path = locate(including, file);
    if (path.empty()) {
      const std::string beside =
          (fs::path(including.path).parent_path() / fs::path(file)).lexically_normal().string();
      fail(SourceLoc{},
           "cannot open " + quote(beside) + " (included from " + from.str() + ")" +
               (search_.empty() ? "" : "; not in the include directories either (" +
                                           listed(search_) + ")"),
           "subsystem files are found relative to the including file, then in the --include-path "
           "and BLOCKSIM_PATH directories");
    }
    std::error_code ec;
    const fs::path real = fs::canonical(path, ec);  // symlinks and `..` resolved
    const std::string canon = ec ? canonical(path) : real.string();
    if (!allowed(fs::path(canon)))
      fail(from,
           "subsystem file " + quote(file) + " (" + quote(canon) +
               ") is outside the directories a diagram may include from: " + listed(roots_),
           "includes stay inside the top diagram's directory tree; allow another directory "
           "with --include-path DIR (repeatable) or BLOCKSIM_PATH=DIR1:DIR2 "
           "(LoadOptions::include_paths from C++)");
    for (std::size_t i = 0; i < chain_.size(); ++i) {
      if (chain_[i].canonical != canon)
        continue;
      std::string cycle;
      for (std::size_t j = i; j < chain_.size(); ++j) cycle += chain_[j].display + " -> ";
      fail(from, "include cycle: " + cycle + path,
           "a subsystem file cannot include itself, directly or through other files");
    }
    std::string text = read_diagram_file(path, from);

    overrides.origin += " (" + path + ")";
    const Source& src = parse(std::move(text), path);
    chain_.push_back({canon, path});
    auto d = load_root(src, overrides, prefix, /*top=*/false);
    chain_.pop_back();
    return d;
  }

  const Registry& registry_;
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

}  // namespace

namespace {

// What loading `text` allocates on the heap, roughly: 9-14 bytes per byte of XML (measured on
// bench/bench_scaling's diagrams), so that a large load fills THP-advised memory
// (engine/infra/huge_pages.h).
std::size_t load_heap_estimate(const std::string& text) {
  return 24 * text.size();
}

}  // namespace

std::unique_ptr<Diagram> load_diagram(const std::string& path, const Registry& registry,
                                      const LoadOptions& options) {
  std::string text = read_diagram_file(path, SourceLoc{});
  const HugeHeap heap(load_heap_estimate(text));
  return Loader(registry, options).load_top(std::move(text), path);
}

std::unique_ptr<Diagram> load_diagram_text(const std::string& text, const std::string& path,
                                           const Registry& registry, const LoadOptions& options) {
  const HugeHeap heap(load_heap_estimate(text));
  return Loader(registry, options).load_top(text, path);
}

}  // namespace engine
