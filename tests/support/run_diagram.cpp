#include "tests/support/run_diagram.h"

#include <filesystem>

#include "blocks/register_all.h"
#include "engine/loading/extra_tags.h"
#include "engine/loading/xml_loader.h"

namespace tests {

const engine::Registry& registry() {
  static const engine::Registry reg = [] {
    engine::Registry r;
    blocks::register_all(r);
    return r;
  }();
  return reg;
}

std::string source_path(const std::string& relative) {
#ifdef BLOCKSIM_SOURCE_DIR
  if (std::filesystem::path(relative).is_relative())
    return (std::filesystem::path(BLOCKSIM_SOURCE_DIR) / relative).string();
#endif
  return relative;
}

namespace {
Run finish(std::unique_ptr<engine::Diagram> d, const engine::SimSettings& overrides) {
  Run r;
  r.diagram = std::shared_ptr<engine::Diagram>(std::move(d));
  r.compiled = engine::compile(r.diagram);
  const std::string where = r.diagram->file().empty() ? r.diagram->name() : r.diagram->file();
  engine::Simulation sim(r.compiled, engine::resolve_settings(r.diagram->settings, overrides, where));
  r.result = sim.run();
  return r;
}
}  // namespace

std::shared_ptr<const engine::CompiledDiagram> compile_text(const std::string& xml,
                                                            const std::string& path) {
  return engine::compile(
      std::shared_ptr<engine::Diagram>(engine::load_diagram_text(xml, path, registry())));
}

Run run_text(const std::string& xml, const engine::SimSettings& overrides, const Sets& sets,
             const std::string& path) {
  engine::LoadOptions lo;
  lo.overrides = sets;
  return finish(engine::load_diagram_text(xml, path, registry(), lo), overrides);
}

Run run_file(const std::string& path, const engine::SimSettings& overrides, const Sets& sets) {
  engine::LoadOptions lo;
  lo.overrides = sets;
  lo.extra_tags = engine::kDiagramExtraTags;
  return finish(engine::load_diagram(source_path(path), registry(), lo), overrides);
}

}  // namespace tests
