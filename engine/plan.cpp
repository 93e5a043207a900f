#include "engine/plan.h"

#include "engine/compile.h"

namespace engine {

ExecPlan build_plan(const CompiledDiagram& cd) {
  const EvalTables& tab = cd.tables;
  ExecPlan plan;
  plan.minor.reserve(cd.minor_order.size());
  for (const int i : cd.minor_order) {
    const ExecEntry& e = cd.order[i];
    const BlockLayout& L = tab.blocks[e.block];
    PlanStep s;
    s.entry = i;
    s.kernel = L.block->kernel(OutputPort{e.output});
    const int k = L.output_begin + e.output;
    s.y = tab.output_offset[k];
    s.ny = tab.output_shape[k].size();
    s.x = L.x_begin;
    s.xd = L.xd_begin;
    s.mem = L.mem_begin;
    if (s.kernel.op != KernelOp::kNone) {
      ++plan.fast_steps;
      s.in_begin = static_cast<int>(plan.in_offset.size());
      s.nin = static_cast<int>(L.block->inputs().size());
      for (int j = 0; j < s.nin; ++j) {
        plan.in_offset.push_back(tab.input_offset[L.input_begin + j]);
        plan.in_size.push_back(tab.input_shape[L.input_begin + j].size());
      }
    }
    plan.minor.push_back(s);
  }
  return plan;
}

}  // namespace engine
