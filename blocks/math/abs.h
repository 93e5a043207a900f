#pragma once
/// Abs: element-wise absolute value.
///
///   y[k] = |u[k]|
///
/// Stateless; out feeds through from in. No zero crossing: |u| is continuous, and its kink at
/// u = 0 only costs the variable-step solver a smaller step.

#include <string>

#include "engine/model/block.h"
#include "engine/model/eval.h"

namespace blocks {

class Abs final : public engine::Block {
 public:
  explicit Abs(std::string id) : Block(std::move(id), "Abs") {
    in_ = declare_input("in", engine::Shape::inherited(), "", "u");
    declare_output("out", engine::Shape::inherited(), &Abs::calc_y, {in_}, "", "|u|", "as in");
  }
  /// Slope sign(u); at u = 0 the side u > 0 (slope 1) is taken.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  std::string nondifferentiable(const engine::Eval& ev) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const { y = ev.input(in_).cwiseAbs(); }

  engine::InputPort in_;
};

}  // namespace blocks
