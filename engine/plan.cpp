#include "engine/plan.h"

#include "engine/compile.h"

namespace engine {

namespace {

// The step of one kernel output whose inputs lie at in_off[i] with in_size[i] elements, or
// kKernel when no specialised step fits (then the caller records a PlanKernel).
bool specialise(const Kernel& k, const int* in_off, const int* in_size, int nin, PlanStep& s,
                ExecPlan& plan) {
  const auto stride = [&](int i) { return in_size[i] == 1 ? 0 : 1; };
  const auto flag = [&](int i) { return static_cast<std::uint8_t>(stride(i) ? 0 : 1 << i); };
  switch (k.op) {
    case KernelOp::kGain:
      if (k.i0 == 0) {
        s.op = PlanOp::kGain;
        s.a = in_off[0];
        s.k0 = k.p0[0];
        return true;
      }
      if (k.i0 == 1) {
        s.op = PlanOp::kGainEw;
        s.a = in_off[0];
        s.flags = flag(0);
        s.b = static_cast<int>(plan.consts.size());
        plan.consts.insert(plan.consts.end(), k.p0, k.p0 + s.n);
        return true;
      }
      return false;  // a matrix gain: the general kernel
    case KernelOp::kSum:
    case KernelOp::kProduct:
      if (nin == 1)
        return false;  // a reduction: the general kernel (Eigen's order)
      if (nin == 2) {
        s.op = k.op == KernelOp::kSum ? PlanOp::kSum2 : PlanOp::kProd2;
        s.a = in_off[0];
        s.b = in_off[1];
        s.flags = flag(0) | flag(1);
        if (k.op == KernelOp::kSum) {
          s.k0 = k.p0[0];
          s.k1 = k.p0[1];
        } else {
          s.flags |= (k.idx[0] ? 16 : 0) | (k.idx[1] ? 32 : 0);
        }
        return true;
      }
      s.op = k.op == KernelOp::kSum ? PlanOp::kSumN : PlanOp::kProdN;
      s.c = nin;
      s.a = static_cast<int>(plan.operands.size());
      plan.operands.insert(plan.operands.end(), in_off, in_off + nin);
      for (int i = 0; i < nin; ++i) plan.operands.push_back(stride(i));
      if (k.op == KernelOp::kSum) {
        s.b = static_cast<int>(plan.consts.size());
        plan.consts.insert(plan.consts.end(), k.p0, k.p0 + nin);
      } else {
        for (int i = 0; i < nin; ++i) plan.operands.push_back(k.idx[i] != 0);
      }
      return true;
    case KernelOp::kCopyInput:
      s.op = PlanOp::kCopy;
      s.a = in_off[0] + k.i0;
      return true;
    case KernelOp::kMux:
      s.op = PlanOp::kMux;
      s.c = nin;
      s.a = static_cast<int>(plan.operands.size());
      for (int i = 0; i < nin; ++i) {
        plan.operands.push_back(in_off[i]);
        plan.operands.push_back(in_size[i]);
      }
      return true;
    case KernelOp::kSelector:
      s.op = PlanOp::kSelector;
      s.a = in_off[0];
      s.b = static_cast<int>(plan.operands.size());
      plan.operands.insert(plan.operands.end(), k.idx, k.idx + s.n);
      return true;
    case KernelOp::kSaturation:
      s.op = PlanOp::kSaturation;
      s.a = in_off[0];
      s.b = static_cast<int>(plan.consts.size());
      for (int j = 0; j < s.n; ++j) plan.consts.push_back(k.p0[k.n0 == 1 ? 0 : j]);  // lo
      for (int j = 0; j < s.n; ++j) plan.consts.push_back(k.p1[k.n1 == 1 ? 0 : j]);  // hi
      return true;
    case KernelOp::kConstant:
      s.op = PlanOp::kConstant;
      s.b = static_cast<int>(plan.consts.size());
      plan.consts.insert(plan.consts.end(), k.p0, k.p0 + s.n);
      return true;
    case KernelOp::kState:
    case KernelOp::kDiscrete:
    case KernelOp::kNone:
      break;
  }
  return false;
}

// Appends the step of one kernel (or kGeneric with a = generic when kernel.op is kNone) of
// block L writing n elements at y.
void add_step(ExecPlan& plan, std::vector<PlanStep>& steps, const EvalTables& tab,
              const BlockLayout& L, const Kernel& kernel, int y, int n, int generic,
              std::vector<int>& off, std::vector<int>& size) {
  PlanStep s;
  s.y = y;
  s.n = n;
  s.a = generic;
  if (kernel.op != KernelOp::kNone) {
    ++plan.fast_steps;
    const int nin = static_cast<int>(L.block->inputs().size());
    off.clear();
    size.clear();
    for (int j = 0; j < nin; ++j) {
      off.push_back(tab.input_offset[L.input_begin + j]);
      size.push_back(tab.input_shape[L.input_begin + j].size());
    }
    if (kernel.op == KernelOp::kState) {
      s.op = PlanOp::kState;
      s.a = L.x_begin;
    } else if (kernel.op == KernelOp::kDiscrete) {
      s.op = PlanOp::kDiscrete;
      s.a = L.xd_begin;
    } else if (kernel.op == KernelOp::kSaturation) {
      specialise(kernel, off.data(), size.data(), nin, s, plan);
      s.c = L.mem_begin;  // the region memory: the block's first mode
    } else if (!specialise(kernel, off.data(), size.data(), nin, s, plan)) {
      s = PlanStep{};
      s.y = y;
      s.n = n;
      s.op = PlanOp::kKernel;
      s.a = static_cast<int>(plan.kernels.size());
      PlanKernel pk;
      pk.kernel = kernel;
      pk.in_begin = static_cast<int>(plan.in_offset.size());
      pk.nin = nin;
      pk.x = L.x_begin;
      pk.xd = L.xd_begin;
      pk.mem = L.mem_begin;
      plan.in_offset.insert(plan.in_offset.end(), off.begin(), off.end());
      plan.in_size.insert(plan.in_size.end(), size.begin(), size.end());
      plan.kernels.push_back(pk);
    }
  }
  steps.push_back(s);
}

}  // namespace

ExecPlan build_plan(const CompiledDiagram& cd) {
  const EvalTables& tab = cd.tables;
  ExecPlan plan;
  plan.minor.reserve(cd.minor_order.size());
  std::vector<int> off, size;
  for (const int i : cd.minor_order) {
    const ExecEntry& e = cd.order[i];
    const BlockLayout& L = tab.blocks[e.block];
    const int k = L.output_begin + e.output;
    add_step(plan, plan.minor, tab, L, L.block->kernel(OutputPort{e.output}),
             tab.output_offset[k], tab.output_shape[k].size(), i, off, size);
  }
  plan.derivatives.reserve(cd.state_blocks.size());
  for (const int b : cd.state_blocks) {
    const BlockLayout& L = tab.blocks[b];
    add_step(plan, plan.derivatives, tab, L, L.block->derivative_kernel(), L.x_begin, L.x_size,
             b, off, size);
  }
  return plan;
}

}  // namespace engine
