#pragma once
/// Load, compile and run a diagram in one call, with every block library registered.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/compiling/compile.h"
#include "engine/model/diagram.h"
#include "engine/model/registry.h"
#include "engine/running/simulation.h"

namespace tests {

/// The registry with every block library (built once).
const engine::Registry& registry();

struct Run {
  std::shared_ptr<engine::Diagram> diagram;
  std::shared_ptr<const engine::CompiledDiagram> compiled;
  engine::RunResult result;
  /// Logged column by name (throws std::out_of_range listing the columns).
  Eigen::VectorXd col(const std::string& name) const { return result.log.column(name); }
};

using Sets = std::vector<std::pair<std::string, std::string>>;

/// Load + compile only.
std::shared_ptr<const engine::CompiledDiagram> compile_text(const std::string& xml,
                                                            const std::string& path = "test.xml");
/// Load + compile + run from text; `overrides` replace the diagram's run settings.
Run run_text(const std::string& xml, const engine::SimSettings& overrides = {},
             const Sets& sets = {}, const std::string& path = "test.xml");
/// Load + compile + run a file (relative paths are relative to the source tree).
Run run_file(const std::string& path, const engine::SimSettings& overrides = {},
             const Sets& sets = {});
/// Absolute path of a file in the source tree.
std::string source_path(const std::string& relative);

}  // namespace tests
