#pragma once
/// Product: multiplies and divides its inputs element-wise, or multiplies the elements of a
/// single input.
///
///   ops "**/"  (inputs in1..in3)   y = u1 .* u2 ./ u3     element-wise, scalars expanded
///   ops "*"    (one input in)      y = Π_k u[k]           scalar output ("/": 1 / Π)
///
/// `ops` holds one '*' or '/' per input; '|' is ignored; a number N means N '*'. Division by
/// zero gives ±inf/NaN (caught by the engine's non-finite output check). Matrix products are
/// not offered (use Gain with a matrix). Stateless; out feeds through from every input.

#include <string>
#include <vector>

#include "engine/model/block.h"

namespace blocks {

class Product final : public engine::Block {
 public:
  /// inputs: expected number of inputs, checked against ops; -1 = as many as ops.
  Product(std::string id, const std::string& ops, int inputs = -1);

  void infer_sizes(engine::SizeContext& ctx) const override;

  engine::Kernel kernel(engine::OutputPort) const override;
  /// Exact: the derivative of the kernel (blocks/jacobian_kernels.h).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  std::vector<int> divide_;  // per input: 1 = divide
  std::vector<engine::InputPort> in_;
  engine::OutputPort out_;
};

}  // namespace blocks
