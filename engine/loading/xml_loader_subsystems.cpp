// Subsystems: a <subsystem> element inline or from a file (found, checked against the
// include policy and include cycles, read and loaded), with its attributes evaluated in the
// including scope as overrides of its parameters.

#include "engine/loading/conditional.h"
#include "engine/loading/plugins.h"
#include "engine/loading/xml_loader_internal.h"

namespace engine::loader_detail {

void Loader::load_subsystem(const Source& src, const pugi::xml_node& n, Diagram& d,
                            const ExpressionScope& scope, const std::string& prefix) {
  const SourceLoc loc = src.at(n);
  std::string id;
  std::optional<std::string> file;
  Overrides overrides;
  overrides.loc = loc;
  // enable, trigger, edge, when_disabled, on_enable: the condition (reserved: never a parameter)
  std::map<std::string, std::string> cond;
  for (auto& [k, v] : raw_attributes(src, n)) {
    if (k == "id") {
      id = v;
    } else if (k == "file") {
      file = v;
    } else if (k == "enable" || k == "trigger" || k == "edge" || k == "when_disabled" ||
               k == "on_enable") {
      cond[k] = v;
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
  std::optional<SubsystemCondition> condition;
  if (!cond.empty())
    condition = read_condition(loc, id, cond, scope, prefix);
  d.add_subsystem(id, std::move(child), loc);
  if (condition) {
    try {
      make_conditional(d, id, std::move(*condition));
    } catch (const DiagramError& e) {
      fail(loc, "subsystem " + quote(id) + ": " + e.what());
    }
  }
}

// The condition attributes of <subsystem>: enable= or trigger= (a signal address in the
// including scope), edge= (triggered), when_disabled= and on_enable= (enabled).
SubsystemCondition Loader::read_condition(const SourceLoc& loc, const std::string& id,
                                          const std::map<std::string, std::string>& attrs,
                                          const ExpressionScope& scope,
                                          const std::string& prefix) {
  const auto get = [&](const char* k) -> std::optional<std::string> {
    const auto it = attrs.find(k);
    if (it == attrs.end()) return std::nullopt;
    note_substitutions(prefix, it->second);  // `${}` in an address: a change compiles
    try {
      return scope.substitute(it->second);
    } catch (const ExpressionError& e) {
      fail(loc, "subsystem " + quote(id) + ": attribute " + quote(k) + ": " + e.what());
    }
  };
  const std::string who = "subsystem " + quote(id);
  const auto enable = get("enable"), trigger = get("trigger"), edge = get("edge");
  const auto when_disabled = get("when_disabled"), on_enable = get("on_enable");
  if (enable && trigger)
    fail(loc, who + " has both enable= and trigger=",
         "a subsystem is either enabled (runs while a signal is > 0) or triggered (runs at its "
         "edges); put a triggered subsystem inside an enabled one to combine them");
  if (!enable && !trigger)
    fail(loc, who + ": " + (edge ? "edge=" : when_disabled ? "when_disabled=" : "on_enable=") +
                  " without enable= or trigger=",
         "enable=\"SIGNAL\" makes an enabled subsystem, trigger=\"SIGNAL\" a triggered one");
  SubsystemCondition c;
  c.loc = loc;
  c.kind = enable ? SubsystemCondition::Kind::kEnabled : SubsystemCondition::Kind::kTriggered;
  c.control = enable ? *enable : *trigger;
  const char* attr = enable ? "enable" : "trigger";
  if (blank(c.control))
    fail(loc, who + ": attribute " + quote(attr) + " is empty",
         "give the address of the control signal in this scope, as in <connect from=...>");
  const auto choice = [&](const char* k, const std::optional<std::string>& v,
                          std::initializer_list<const char*> allowed) -> int {
    if (!v) return 0;
    int i = 0;
    std::string list;
    for (const char* a : allowed) {
      if (*v == a) return i;
      list += std::string(i ? ", " : "") + quote(a);
      ++i;
    }
    fail(loc, who + ": attribute " + quote(k) + ": expected one of " + list + ", got " +
                  quote(*v));
  };
  if (enable) {
    if (edge)
      fail(loc, who + ": edge= belongs to a triggered subsystem (trigger=), not an enabled one");
    c.reset_outputs = choice("when_disabled", when_disabled, {"held", "reset"}) == 1;
    c.reset_states = choice("on_enable", on_enable, {"held", "reset"}) == 1;
  } else {
    if (when_disabled || on_enable)
      fail(loc, who + ": " + (when_disabled ? "when_disabled=" : "on_enable=") +
                    " belongs to an enabled subsystem (enable=), not a triggered one",
           "a triggered subsystem holds its outputs and states between triggers");
    c.edge = static_cast<SubsystemCondition::Edge>(
        choice("edge", edge, {"rising", "falling", "either"}));
  }
  return c;
}

std::unique_ptr<Diagram> Loader::load_file(const Source& including, const std::string& file,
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

// <plugin file="..."/>: a block plugin, found as a subsystem file is (beside the including file,
// then in the include directories) and allowed only inside the same directories.
void Loader::load_plugin_element(const Source& src, const pugi::xml_node& n,
                                 const ExpressionScope& scope, const std::string& prefix) {
  static const std::vector<std::string> kPluginAttrs = {"file"};
  const NodeAttrs a(src, n, kPluginAttrs);
  expect_empty(src, n);
  const SourceLoc loc = a.loc();
  if (const auto raw = a.get("file")) note_substitutions(prefix, *raw);  // a change reloads
  const std::string file = a.require("file", scope);
  const std::string path = locate(src, file);
  if (path.empty()) {
    const std::string beside =
        (fs::path(src.path).parent_path() / fs::path(file)).lexically_normal().string();
    fail(loc,
         "cannot open block plugin " + quote(beside) + ": no such file" +
             (search_.empty() ? "" : "; not in the include directories either (" +
                                         listed(search_) + ")"),
         "a plugin file is found relative to the including file, then in the --include-path "
         "and BLOCKSIM_PATH directories");
  }
  std::error_code ec;
  const fs::path real = fs::canonical(path, ec);
  const std::string canon = ec ? canonical(path) : real.string();
  if (!allowed(fs::path(canon)))
    fail(loc,
         "block plugin " + quote(file) + " (" + quote(canon) +
             ") is outside the directories a diagram may include from: " + listed(roots_),
         "allow another directory with --include-path DIR (repeatable) or "
         "BLOCKSIM_PATH=DIR1:DIR2, or load it with --plugin FILE");
  use_plugin(loc, file, path);
}

void Loader::use_plugin(const SourceLoc& from, const std::string& file, const std::string& path) {
  std::shared_ptr<const Plugin> p;
  try {
    p = load_block_plugin(path);
  } catch (const PluginError& e) {
    fail(from, e.what(),
         "a block plugin is built with blocksim_add_block_library against this blocksim's "
         "installed package (docs/adding-a-block.md, \"As a plugin\")");
  }
  if (!own_registry_) {
    own_registry_ = std::make_shared<Registry>(*registry_);
    registry_ = own_registry_.get();
  }
  try {
    add_plugin_types(*own_registry_, *p);
  } catch (const PluginError& e) {
    fail(from, e.what());
  }
  for (const auto& r : table_->plugins)
    if (r.sha256 == p->sha256 && r.path == path) return;  // named twice: recorded once
  hash_.add(p->sha256);
  table_->plugins.push_back({file, path, p->sha256});
}

}  // namespace engine::loader_detail
