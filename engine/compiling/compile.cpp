// compile(): the passes in order (engine/compiling/compile_passes.h lists them and their files),
// and the look-ups of a CompiledDiagram.

#include "engine/compiling/compile.h"

#include "engine/compiling/compile_passes.h"
#include "engine/infra/huge_pages.h"
#include "engine/loading/parameters.h"

namespace engine {
namespace compile_detail {

void Compiler::error(const SourceLoc& loc, std::string message, std::string hint, int block,
                     std::string port) {
  Diagnostic d;
  d.loc = loc;
  if (block >= 0) {
    d.block = flat_[block].qid;
    d.block_type = flat_[block].block->type();
  }
  d.port = std::move(port);
  d.message = std::move(message);
  d.hint = std::move(hint);
  problems_.push_back(std::move(d));
}

std::shared_ptr<const CompiledDiagram> Compiler::finish() {
  if (!problems_.empty()) throw DiagramError(std::move(problems_));
  out_->source = diagram_;
  out_->name = diagram_->name();
  out_->file = diagram_->file();
  out_->plan = build_plan(*out_);
  return out_;
}

}  // namespace compile_detail

int CompiledDiagram::find_block(const std::string& qualified_id) const {
  for (int b = 0; b < num_blocks(); ++b)
    if (tables.blocks[b].id == qualified_id) return b;
  return -1;
}

std::pair<int, int> CompiledDiagram::find_output(const std::string& address) const {
  const auto dot = address.rfind('.');
  if (dot != std::string::npos) {
    const int b = find_block(address.substr(0, dot));
    if (b >= 0) {
      const int k = tables.blocks[b].block->output_index(address.substr(dot + 1));
      if (k >= 0) return {b, k};
    }
  }
  Diagnostic d;
  d.loc.file = file;
  d.message = "no output '" + address + "' in the flattened diagram";
  throw DiagramError(d);
}

std::shared_ptr<const CompiledDiagram> compile(std::shared_ptr<const Diagram> diagram) {
  return compile(std::move(diagram), {});
}

std::shared_ptr<const CompiledDiagram> compile(std::shared_ptr<const Diagram> diagram,
                                               const std::vector<LogRequest>& extra_logs) {
  ENGINE_DEMAND(diagram != nullptr);
  // About 150-350 heap bytes per block (bench/bench_scaling): a large compile fills THP-advised
  // memory (engine/infra/huge_pages.h).
  const std::size_t blocks = diagram->parameters != nullptr ? diagram->parameters->blocks().size()
                                                            : diagram->blocks().size();
  const HugeHeap heap(400 * blocks);
  compile_detail::Compiler c(std::move(diagram));
  c.flatten();
  c.connect();
  // Shapes need every connection; go on only if resolution succeeded.
  if (c.ok()) c.infer_shapes();
  if (c.ok()) {
    c.layout();
    c.collect_rates();
    c.order();
    c.resolve_logs(extra_logs);
  }
  return c.finish();
}

}  // namespace engine
