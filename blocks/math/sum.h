#pragma once
/// Sum: adds and subtracts its inputs element-wise, or sums the elements of a single input.
///
///   signs "+-+"  (inputs in1..in3)   y = u1 − u2 + u3      element-wise, scalars expanded
///   signs "+"    (one input in)      y = Σ_k u[k]          scalar output ("-": −Σ)
///
/// `signs` holds one '+' or '-' per input; '|' is a spacer and ignored (Simulink "|+-"); a
/// number N means N '+' signs. Stateless; out feeds through from every input.

#include <string>
#include <vector>

#include "engine/model/block.h"

namespace engine {
class Attributes;
}

namespace blocks {

class Sum final : public engine::Block {
 public:
  /// inputs: expected number of inputs, checked against signs; -1 = as many as signs.
  Sum(std::string id, const std::string& signs, int inputs = -1);

  void infer_sizes(engine::SizeContext& ctx) const override;

  engine::Kernel kernel(engine::OutputPort) const override;
  /// Exact: the derivative of the kernel (blocks/jacobian_kernels.h).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  std::vector<double> signs_;  // +1 / -1 per input
  std::vector<engine::InputPort> in_;
  engine::OutputPort out_;
};

/// Parses a Simulink sign/operator list: keeps the characters in `allowed`, drops '|', and
/// expands a plain number N to N copies of allowed[0]. Throws ParameterError(param) on any
/// other character or an empty list.
/// The operator list of Sum/Product from the attribute `name` ("signs"/"ops") and/or
/// "inputs" (N alone gives N copies of `plus`); `inputs` is set to the given number of inputs,
/// or -1 when absent.
std::string operator_list_attribute(engine::Attributes& p, const char* name, char plus,
                                    int& inputs);

std::string parse_operator_list(const std::string& param, const std::string& text,
                                const std::string& allowed);

}  // namespace blocks
