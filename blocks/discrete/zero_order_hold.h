#pragma once
/// ZeroOrderHold: samples its input at the hits and holds it in between.
///
///   y(t) = u(t_k)   for t_k <= t < t_{k+1},   t_k = offset + k·period
///
/// No state: the engine computes a discrete block's outputs at its hits only and holds them.
/// out feeds through from in (at the hits).

#include <string>

#include "engine/model/block.h"

namespace blocks {

class ZeroOrderHold final : public engine::Block {
 public:
  /// period > 0, 0 <= offset < period.
  ZeroOrderHold(std::string id, double period, double offset);

  engine::Kernel kernel(engine::OutputPort) const override;
  /// Exact: ∂y/∂u = I at a hit (the value the hold passes on).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  engine::InputPort in_;
};

}  // namespace blocks
