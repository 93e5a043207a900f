// Loading a diagram: the whole file read, then its <diagram> root (parameters, settings,
// elements); the loader's parts are listed in engine/loading/xml_loader_internal.h.

#include "engine/loading/xml_loader.h"

#include "engine/infra/huge_pages.h"
#include "engine/loading/xml_loader_internal.h"

namespace engine {

namespace loader_detail {

namespace {

const std::vector<std::string> kSettings = {"t_end", "output_step", "solver", "rtol",
                                            "atol",  "max_step",    "step",
                                            "restart", "linear_solver"};
const std::vector<std::string> kMetadata = {"figure", "title", "description"};

}  // namespace

std::unique_ptr<Diagram> Loader::load_top(std::string text, const std::string& path) {
  set_roots(path);
  table_->include_dirs = search_;  // the run record lists them (engine/output/run_record.h)
  Overrides set;
  set.origin = "--set";
  set.loc = SourceLoc{path, 0, 0};
  // --set values are taken by path where each parameter or attribute is loaded (paths_).
  top_path_ = path;
  table_->add_scope("", "", false);
  // --plugin files (as given, relative to the current directory): before the diagram's text.
  for (const auto& file : options_.plugins) {
    const SourceLoc from{options_.plugin_origin, 0, 0};
    if (blank(file)) fail(from, "expected a block plugin file, got an empty text");
    std::error_code ec;
    if (!fs::exists(fs::path(file), ec))
      fail(from, "cannot open block plugin " + quote(file) + ": no such file");
    use_plugin(from, file, file);
  }
  const Source& src = parse(std::move(text), path);
  chain_.push_back({path.empty() ? "" : canonical(path), path});
  auto d = load_root(src, set, "", /*top=*/true);
  chain_.pop_back();
  paths_.check_all_used(*table_, path);
  d->source_hash = hash_.hex();
  table_->registry = own_registry_;
  d->parameters = table_;
  return d;
}

// A <diagram> root: of the top file (`top`) or of a subsystem file.
std::unique_ptr<Diagram> Loader::load_root(const Source& src, const Overrides& overrides,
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

void Loader::load_settings(const NodeAttrs& attrs, const ExpressionScope& scope, Diagram& d) {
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

}  // namespace loader_detail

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
  const std::string file = find_diagram_file(path, options);
  std::string text = loader_detail::read_diagram_file(file, SourceLoc{});
  const HugeHeap heap(load_heap_estimate(text));
  return loader_detail::Loader(registry, options).load_top(std::move(text), file);
}

std::unique_ptr<Diagram> load_diagram_text(const std::string& text, const std::string& path,
                                           const Registry& registry, const LoadOptions& options) {
  const HugeHeap heap(load_heap_estimate(text));
  return loader_detail::Loader(registry, options).load_top(text, path);
}

}  // namespace engine
