#include "blocks/math/selector.h"

#include <algorithm>

#include "blocks/math/checks.h"

namespace blocks {

Selector::Selector(std::string id, std::vector<int> indices)
    : Block(std::move(id), "Selector"), indices_(std::move(indices)) {
  if (indices_.empty())
    throw engine::ParameterError("indices", "expected at least one index");
  for (int i : indices_)
    if (i < 1)
      throw engine::ParameterError("indices",
                                   "expected 1-based indices >= 1, got " + std::to_string(i));
  in_ = declare_input("in", engine::Shape::inherited());
  out_ = declare_output("out", engine::Shape::vector(static_cast<int>(indices_.size())),
                        &Selector::calc_y, {in_});
}

void Selector::infer_sizes(engine::SizeContext& ctx) const {
  const engine::Shape u = ctx.input(in_);
  const int top = *std::max_element(indices_.begin(), indices_.end());
  if (u.known() && top > u.size())
    ctx.fail("index " + std::to_string(top) + " exceeds input 'in' of size " + u.str());
}

engine::Kernel Selector::kernel(engine::OutputPort) const {
  engine::Kernel k;
  k.op = engine::KernelOp::kSelector;
  k.idx = indices_.data();
  k.n0 = static_cast<int>(indices_.size());
  return k;
}

void Selector::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  engine::run_kernel(kernel(out_), ev.kernel_args(y));  // y[j] = u[indices[j]]
}

}  // namespace blocks
