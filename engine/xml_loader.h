#pragma once
/// Load a diagram from XML (format: README "XML diagram format").
///
///   <diagram name="..." t_end="20" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.01">
///     <param name="mu" value="1"/>
///     <block id="x1" type="Integrator" x0="2"/>
///     <subsystem id="k1" file="fig_5_4_steering_rate.xml" alpha="-pi/6"/>
///     <subsystem id="inner"> <inport name="u"/> ... <outport name="y" from="g.out"/> </subsystem>
///     <connect from="x2.out" to="x1.in"/>
///     <log signal="x1.out" name="x"/>
///   </diagram>
///
/// Parameters: `<param>` values are expressions over earlier parameters. A file subsystem sees
/// only its own parameters (its attributes override them, evaluated in the including scope); an
/// inline subsystem also sees the enclosing scope. `--set` overrides top-level parameters.
/// Every problem throws DiagramError with file:line[:column], block id/type and a hint.

#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "engine/diagram.h"
#include "engine/registry.h"

namespace engine {

struct LoadOptions {
  /// Top-level parameter overrides (`--set name=value`); an unknown name is an error.
  std::vector<std::pair<std::string, std::string>> overrides;
  /// Extra element tags kept verbatim in Diagram::extras (e.g. "figure"); any other unknown
  /// element is an error.
  std::set<std::string> extra_tags;
};

/// Load `path` and every subsystem file it includes (relative to the including file).
std::unique_ptr<Diagram> load_diagram(const std::string& path, const Registry& registry,
                                      const LoadOptions& options = {});

/// Load from text; `path` names it in messages and anchors relative subsystem files.
std::unique_ptr<Diagram> load_diagram_text(const std::string& text, const std::string& path,
                                           const Registry& registry,
                                           const LoadOptions& options = {});

}  // namespace engine
