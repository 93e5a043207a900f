#pragma once
/// Atan2: four-quadrant arctangent, element-wise.
///
///   y[k] = atan2(y_in[k], x_in[k])  in (−π, π]
///
/// in2 is as in1 or a scalar; scalars are expanded. The output jumps by 2π where the point crosses the negative x axis;
/// follow it with Unwrap for a continuous angle. Stateless; out feeds through from both inputs.

#include <string>

#include "engine/model/block.h"

namespace blocks {

class Atan2 final : public engine::Block {
 public:
  explicit Atan2(std::string id);
  void infer_sizes(engine::SizeContext& ctx) const override;
  /// d atan2(y, x) = (x dy - y dx) / (x² + y²); not differentiable at the origin and on the
  /// negative x axis (the 2 pi jump).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  std::string nondifferentiable(const engine::Eval& ev) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  engine::InputPort y_, x_;
  engine::OutputPort out_;
};

}  // namespace blocks
