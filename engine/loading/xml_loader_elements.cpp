// Elements: every child of a diagram body but <param>: <block> (its type, attributes and
// factory), <inport>, <outport>, <connect>, <log>, the extra elements kept verbatim, and the
// unknown ones refused.

#include <cmath>
#include <cstring>

#include "engine/loading/create_block.h"
#include "engine/loading/xml_loader_internal.h"

namespace engine::loader_detail {

namespace {

// ---- vocabulary of the format ----------------------------------------------------------------

// (<plugin> is read before the others, engine/loading/xml_loader_subsystems.cpp; it is not
// listed here so that the message about an unknown element stays as it was.)
const std::vector<std::string> kElements = {"param",   "block",   "subsystem", "inport",
                                            "outport", "connect", "log"};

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

}  // namespace

// Every non-<param> child of `body` in document order.
void Loader::load_elements(const Source& src, const pugi::xml_node& body, Diagram& d,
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
  // Block plugins first: their types serve every block of the body, wherever they stand.
  for (const pugi::xml_node& n : body.children())
    if (n.type() == pugi::node_element && std::strcmp(n.name(), "plugin") == 0)
      load_plugin_element(src, n, scope, prefix);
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
    if (tag == "param" || tag == "plugin")
      continue;  // done by load_params, above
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
      static const std::vector<std::string> kOutportAttrs = {"name", "from", "initial"};
      const NodeAttrs a(src, n, kOutportAttrs);
      expect_empty(src, n);
      const std::string name = a.require("name", scope), from = a.require("from", scope);
      d.add_outport(name, from, a.loc());
      // initial=: the output of an enabled or triggered subsystem before it first runs
      if (const auto text = a.get("initial", scope)) {
        double v = 0.0;
        try {
          v = scope.evaluate_scalar(*text);
        } catch (const std::exception& e) {
          fail(a.loc(), "outport " + quote(name) + ": attribute 'initial': " + e.what());
        }
        if (!std::isfinite(v))
          fail(a.loc(), "outport " + quote(name) + ": attribute 'initial': expected a finite "
                        "number, got " + format_double(v));
        d.set_outport(name, from, v);
      }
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

[[noreturn]] void Loader::unknown_element(const Source& src, const pugi::xml_node& n) const {
  std::vector<std::string> known = kElements;
  known.insert(known.end(), options_.extra_tags.begin(), options_.extra_tags.end());
  std::string msg = "unknown element <" + text::clip(n.name()) + "> (known: " + listed(known) + ")";
  const auto close = closest_names(n.name(), known, 2, 1);
  if (!close.empty())
    msg += "; did you mean <" + close.front() + ">?";
  fail(src.at(n), msg);
}

void Loader::load_block(const Source& src, const pugi::xml_node& n, Diagram& d,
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
  const Registry::Entry* entry = registry_->find(type);
  if (!entry && type == "python") {  // registered by the Python module only
    const pugi::xml_attribute cls = n.attribute("class");
    fail(loc,
         "block type 'python'" +
             (cls ? " (class " + quote(text::clip(cls.value())) + ")" : std::string()) +
             " is a block written in Python: it runs only when the diagram is loaded from "
             "Python (blocksim.load)",
         "", qid);
  }
  if (!entry) {
    const auto close = registry_->suggestions(type);
    fail(loc,
         "unknown block type " + quote(type) +
             (close.empty() ? "" : " (" + did_you_mean(close) + ")"),
         "`blocksim blocks` lists the registered types", qid);
  }

  Attributes attrs(id, type, std::move(rest), scope);  // its texts are recorded below
  // The data files the block may read (FromFile), found from the file that holds it.
  struct BlockDataFiles final : DataFiles {
    Loader& loader;
    const Source& src;
    BlockDataFiles(Loader& l, const Source& s) : loader(l), src(s) {}
    File read(const std::string& attribute, const std::string& name) const override {
      return loader.read_data_file(src, attribute, name);
    }
  } data_files(*this, src);
  attrs.set_data_files(&data_files);
  std::unique_ptr<Block> block;
  try {
    block = create_block(*registry_, type, id, attrs);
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
  } catch (...) {  // a plugin's factory may throw anything
    fail(loc, "the block's factory threw an exception that is not a std::exception", "", qid,
         type);
  }
  record_attributes(loc, id, qid, type, *entry, substitutes ? written : attrs.all(), attrs, scope,
                    prefix);
  d.add_block(std::move(block), loc);
}

// The factory stopped at a missing required attribute; an attribute it never read may be
// that one misspelt (`<block type="Gain" gian="2"/>`): report the missing one and every
// unknown one (checked against the type's documented parameters), with suggestions.
[[noreturn]] void Loader::missing_and_unknown(const SourceLoc& loc, const std::string& missing_msg,
                                              const std::string& hint, const Attributes& attrs,
                                              const std::string& missing, const std::string& qid,
                                              const std::string& type) const {
  std::vector<std::string> known = attrs.asked();
  if (const Registry::Entry* e = registry_->find(type))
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

}  // namespace engine::loader_detail
