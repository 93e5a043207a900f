// Subsystems: a <subsystem> element inline or from a file (found, checked against the
// include policy and include cycles, read and loaded), with its attributes evaluated in the
// including scope as overrides of its parameters.

#include "engine/loading/xml_loader_internal.h"

namespace engine::loader_detail {

void Loader::load_subsystem(const Source& src, const pugi::xml_node& n, Diagram& d,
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

}  // namespace engine::loader_detail
