#pragma once
/// MinMax: smallest or largest value, element-wise over the inputs or over the elements of a
/// single input.
///
///   N >= 2 inputs   y[k] = min_i u_i[k]   (or max)      element-wise, scalars expanded
///   1 input         y = min_k u[k]        (or max)      scalar output
///
/// Stateless; out feeds through from every input. No zero crossings: the output is
/// continuous, its kinks only cost the variable-step solver a smaller step.

#include <string>
#include <vector>

#include "engine/model/block.h"

namespace blocks {

class MinMax final : public engine::Block {
 public:
  /// function: "min" or "max"; inputs >= 1.
  MinMax(std::string id, const std::string& function, int inputs);

  void infer_sizes(engine::SizeContext& ctx) const override;
  /// Slope 1 for the input (element) that gives the value, 0 for the others; at a tie the
  /// first of the tied ones (the one calc returns) is taken.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  std::string nondifferentiable(const engine::Eval& ev) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  bool max_;
  std::vector<engine::InputPort> in_;
  engine::OutputPort out_;
};

}  // namespace blocks
