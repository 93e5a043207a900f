// Parameters: the <param> elements of a diagram and their expressions, with --set and a
// subsystem element's attributes overriding them; --set of block attributes by path; the
// ParameterTable entry of every block attribute.

#include <unordered_map>

#include "engine/loading/xml_loader_internal.h"

namespace engine::loader_detail {

// Every <param> child of `body`, in order, with overrides applied.
void Loader::load_params(const Source& src, const pugi::xml_node& body, Diagram& d,
                         ExpressionScope& scope, const Overrides& overrides,
                         const std::string& prefix) {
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

// The params named by the `${name}`s of `text` are used by the structure (engine/compiling/reinit.h).
void Loader::note_substitutions(const std::string& prefix, const std::string& text) {
  for (std::size_t open = text.find("${"); open != std::string::npos;
       open = text.find("${", open + 2)) {
    const std::size_t close = text.find('}', open + 2);
    if (close == std::string::npos)
      return;  // substitute() reports it
    table_->note_structure(prefix, text.substr(open + 2, close - open - 2));
  }
}

// `--set qid.attr=V` for block `qid`: V replaces the written attribute or adds it; an
// attribute the block type does not document is an unknown path.
void Loader::apply_attribute_overrides(const SourceLoc& loc, const std::string& qid,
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
    if (const Registry::Entry* e = registry_->find(type))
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
void Loader::record_attributes(const SourceLoc& loc, const std::string& id,
                               const std::string& qid, const std::string& type,
                               const Registry::Entry& reg, const Raw& written,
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

}  // namespace engine::loader_detail
