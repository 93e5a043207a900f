#include "blocksim/blocksim.h"

#include <cstdio>

#include "blocks/register_all.h"
#include "blocksim/free_inputs.h"
#include "engine/output/output.h"
#include "engine/loading/extra_tags.h"
#include "engine/loading/xml_loader.h"

namespace blocksim {

namespace {

std::shared_ptr<const engine::Registry> every_block_type() {
  auto reg = std::make_shared<engine::Registry>();
  blocks::register_all(*reg);
  return reg;
}

}  // namespace

Model Model::load(const std::string& file, Options options) {
  Model m;
  m.file_ = file;
  m.options_ = std::move(options);
  m.builtins_ = every_block_type();
  m.sets_ = m.options_.sets;
  auto d = m.load_bound(m.sets_, m.free_inputs_, m.registry_);
  m.compiled_ = engine::compile(d, m.extra_logs());
  m.diagram_ = std::move(d);
  return m;
}

std::shared_ptr<const engine::Diagram> Model::read(const std::string& file,
                                                   const Options& options) {
  Model m;
  m.file_ = file;
  m.options_ = options;
  m.builtins_ = m.registry_ = every_block_type();
  return m.load_with(options.sets);
}

std::shared_ptr<engine::Diagram> Model::load_bound(
    const std::vector<std::pair<std::string, std::string>>& sets,
    std::vector<std::string>& free_inputs,
    std::shared_ptr<const engine::Registry>& registry) const {
  auto d = load_with(sets);
  registry = d->parameters && d->parameters->registry ? d->parameters->registry : builtins_;
  if (!options_.free_inputs) return d;
  FreeInputs f = with_free_inputs(std::move(d));
  free_inputs = std::move(f.names);
  return f.diagram;
}

std::shared_ptr<engine::Diagram> Model::load_with(
    const std::vector<std::pair<std::string, std::string>>& sets) const {
  engine::LoadOptions lo;
  lo.overrides = sets;
  if (options_.figures) lo.extra_tags = engine::kDiagramExtraTags;
  lo.include_paths = options_.include_paths;
  lo.plugins = options_.plugins;
  lo.plugin_origin = options_.plugin_origin;
  return std::shared_ptr<engine::Diagram>(engine::load_diagram(file_, *builtins_, lo));
}

std::vector<engine::LogRequest> Model::extra_logs() const {
  std::vector<engine::LogRequest> out;
  for (const auto& [addr, name] : options_.logs)
    out.push_back({addr, name, {options_.log_origin, 0, 0}});
  for (const auto& id : options_.log_states) {
    engine::LogRequest lr;
    lr.name = lr.state = id;
    lr.loc = engine::SourceLoc{options_.log_state_origin, 0, 0};
    out.push_back(std::move(lr));
  }
  return out;
}

Model& Model::set(const std::string& path, const std::string& expression) {
  auto sets = sets_;
  sets.emplace_back(path, expression);
  engine::ReinitReport rep;
  // Fast path: the dependents of `path` evaluated again, their blocks made again; no file read.
  if (auto cd = engine::reparameterize(*compiled_, *registry_, path, expression, &rep)) {
    diagram_ = cd->source;
    compiled_ = std::move(cd);
    sets_ = std::move(sets);
    recompiled_ = false;
    reloaded_ = false;
    reinit_ = std::move(rep);
    return *this;
  }
  const bool needs_compile = rep.needs_compile;
  std::vector<std::string> free_inputs;
  std::shared_ptr<const engine::Registry> registry;
  auto fresh = load_bound(sets, free_inputs, registry);  // throws for an unknown path; nothing changed yet
  std::shared_ptr<const engine::CompiledDiagram> cd;
  if (!needs_compile) cd = engine::reinitialize(*compiled_, fresh, &rep);
  recompiled_ = cd == nullptr;
  reloaded_ = true;
  if (!cd) cd = engine::compile(fresh, extra_logs());
  compiled_ = std::move(cd);
  diagram_ = std::move(fresh);
  free_inputs_ = std::move(free_inputs);
  registry_ = std::move(registry);
  sets_ = std::move(sets);
  reinit_ = std::move(rep);
  return *this;
}

Model Model::with_logs(const std::vector<std::pair<std::string, std::string>>& logs,
                       const std::vector<std::string>& log_states) const {
  Model m = *this;
  m.options_.logs.insert(m.options_.logs.end(), logs.begin(), logs.end());
  m.options_.log_states.insert(m.options_.log_states.end(), log_states.begin(), log_states.end());
  if (!logs.empty() || !log_states.empty()) m.compiled_ = engine::compile(diagram_, m.extra_logs());
  return m;
}

Model& Model::set(const std::vector<std::pair<std::string, std::string>>& changes) {
  Model trial = *this;
  try {
    for (const auto& [path, expression] : changes) trial.set(path, expression);
    *this = std::move(trial);
    return *this;
  } catch (const engine::DiagramError&) {
    if (changes.size() < 2) throw;
  }
  auto sets = sets_;
  sets.insert(sets.end(), changes.begin(), changes.end());
  std::vector<std::string> free_inputs;
  std::shared_ptr<const engine::Registry> registry;
  auto fresh = load_bound(sets, free_inputs, registry);  // throws the located error; nothing changed yet
  engine::ReinitReport rep;
  std::shared_ptr<const engine::CompiledDiagram> cd = engine::reinitialize(*compiled_, fresh, &rep);
  recompiled_ = cd == nullptr;
  reloaded_ = true;
  if (!cd) cd = engine::compile(fresh, extra_logs());
  compiled_ = std::move(cd);
  diagram_ = std::move(fresh);
  free_inputs_ = std::move(free_inputs);
  registry_ = std::move(registry);
  sets_ = std::move(sets);
  reinit_ = std::move(rep);
  return *this;
}

Model& Model::set(const std::string& path, double value) {
  return set(path, engine::format_double(value));
}

Model& Model::set(const std::string& path, const Eigen::VectorXd& value) {
  std::string text = "[";
  for (Eigen::Index i = 0; i < value.size(); ++i)
    text += (i ? " " : "") + engine::format_double(value[i]);
  return set(path, text + "]");
}

Result Model::run(const engine::SimSettings& settings) const {
  const engine::RunSettings rs = engine::resolve_settings(diagram_->settings, settings, file_);
  engine::Simulation sim(compiled_, rs);
  engine::check_output_cap(sim.columns(), sim.time_grid().rows(), options_.max_output_bytes, rs.loc);
  return Result(sim.run());
}

engine::LinearModel Model::linearize(const std::vector<std::string>& inputs,
                                     const std::vector<std::string>& outputs, double at,
                                     const engine::SimSettings& settings,
                                     double sample_time) const {
  engine::LinearizeRequest q;
  q.inputs = inputs;
  q.outputs = outputs;
  q.at = at;
  q.sample_time = sample_time;
  return engine::linearize(compiled_, engine::resolve_settings(diagram_->settings, settings, file_),
                           q);
}

}  // namespace blocksim
