#include "blocks/math/product.h"

#include "blocks/jacobian_kernels.h"
#include "blocks/math/elementwise.h"
#include "blocks/math/port_names.h"
#include "blocks/math/sum.h"
#include "engine/infra/errors.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kProductRegistration{
    {.type = "Product",
     .category = "math",
     .summary = "Multiply/divide inputs element-wise, or multiply the elements of one input",
     .ports = {{"in1..inN", "in", "inherited", "-", "u_i ('in' when N = 1)"}},
     .params = {{"ops", "string", "**", "-",
                 "one '*' or '/' per input ('|' ignored; N means N '*'); a single operator "
                 "multiplies the elements of its input",
                 ""},
                {"inputs", "int", "(from ops)", "-",
                 "number of inputs; checked against ops, or alone gives N '*'", "", ">= 1"}},
     .equation = "y = u1 .* u2 ./ u3 ... (scalars expanded); one input: y = Π_k u[k]",
     .reference = "",
     .notes = "Stateless; out feeds through from every input. No matrix product (use Gain)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      int n = -1;
      const std::string ops = operator_list_attribute(p, "ops", '*', n);
      return std::make_unique<Product>(id, ops, n);
    }};

Product::Product(std::string id, const std::string& ops, int inputs)
    : Block(std::move(id), "Product") {
  const std::string list = parse_operator_list("ops", ops, "*/");
  if (inputs >= 0 && inputs != static_cast<int>(list.size()))
    throw engine::ParameterError("ops", "expected " + std::to_string(inputs) +
                                            " operators (one per input), got " +
                                            std::to_string(list.size()) + " in '" + ops + "'");
  for (std::size_t i = 0; i < list.size(); ++i) {
    divide_.push_back(list[i] == '/');
    in_.push_back(
        declare_input(numbered_port("in", static_cast<int>(i), static_cast<int>(list.size())),
                      engine::Shape::inherited(), "", "u_i ('in' when N = 1)"));
  }
  const engine::Shape out = in_.size() == 1 ? engine::Shape::scalar() : engine::Shape::inherited();
  out_ = declare_output("out", out, &Product::calc_y, engine::Feedthrough(in_), "", "y",
                        "common shape / 1");
}

void Product::infer_sizes(engine::SizeContext& ctx) const {
  if (in_.size() > 1)
    infer_elementwise(*this, ctx, out_);
}

engine::Kernel Product::kernel(engine::OutputPort) const {
  engine::Kernel k;
  k.op = engine::KernelOp::kProduct;
  k.idx = divide_.data();
  k.n0 = static_cast<int>(divide_.size());
  return k;
}

void Product::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  engine::run_kernel(kernel(out_), ev.kernel_args(y));  // y = Π_i u_i^(±1) (one input: Π u[k])
}

bool Product::output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                              engine::JacobianSink& J) const {
  return kernel_jacobian(kernel(o), ev, ev.output_shape(o).size(), J);
}

}  // namespace blocks
