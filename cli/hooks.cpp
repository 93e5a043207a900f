// Domain hooks of the run and check commands. The engine knows nothing of figures or path
// checks; the CLI links the libraries that do and calls them here.

#include "cli/options.h"

namespace cli {

std::set<std::string> extra_tags() { return {}; }

void after_run(const Options&, const engine::Diagram&, const engine::CompiledDiagram&,
               const engine::RunResult&, const std::string&) {}

std::vector<std::string> check_warnings(const engine::Diagram&, const engine::CompiledDiagram&) {
  return {};
}

}  // namespace cli
