#include "blocks/math/selector.h"

#include <algorithm>

#include "blocks/jacobian_kernels.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kSelectorRegistration{
    {.type = "Selector",
     .category = "math",
     .summary = "Pick elements by 1-based index",
     .ports = {},
     .params = {{"indices", "vector", "", "-", "1-based indices into the input", "[2 1]", ">= 1"}},
     .equation = "y[j] = u[indices[j]]",
     .reference = "",
     .notes = "Stateless; out feeds through. Indices beyond the input size are an error."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Selector>(
          id, checks::integers("indices", p.require<Eigen::VectorXd>("indices")));
    }};

Selector::Selector(std::string id, std::vector<int> indices)
    : Block(std::move(id), "Selector"), indices_(std::move(indices)) {
  if (indices_.empty())
    throw engine::ParameterError("indices", "expected at least one index");
  for (int i : indices_)
    if (i < 1)
      throw engine::ParameterError("indices",
                                   "expected 1-based indices >= 1, got " + std::to_string(i));
  in_ = declare_input("in", engine::Shape::inherited(), "", "u");
  out_ = declare_output("out", engine::Shape::vector(static_cast<int>(indices_.size())),
                        &Selector::calc_y, {in_}, "", "y", "len(indices)");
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

bool Selector::output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                               engine::JacobianSink& J) const {
  return kernel_jacobian(kernel(o), ev, ev.output_shape(o).size(), J);
}

}  // namespace blocks
