#pragma once
/// BackwardDifference: sampled rate estimate, element-wise. The "Derivative" of the feedback
/// signal chain, Fig 7.2 (SPEC 4.10); the method is not given (ER-30), proposal P-6: backward
/// difference at the 1 ms sample.
///
///   y[k] = (u[k] − u[k−1]) / T   (k ≥ 1),    y[0] = 0           T = period
///
/// Discrete states "u_prev" (n, the input at the previous hit) and "primed" (1: 0 until the
/// first hit has stored u_prev); sample time (period, offset). The first output is 0 because
/// there is no previous sample (a rate estimate from power-up, not a jump from an assumed
/// u[−1] = 0). out feeds through from in (y[k] uses u[k]).

#include <string>

#include "engine/model/block.h"

namespace blocks {

class BackwardDifference final : public engine::Block {
 public:
  /// period > 0 [s], 0 <= offset < period.
  BackwardDifference(std::string id, double period, double offset);

  void infer_sizes(engine::SizeContext& ctx) const override;
  void update_discrete(const engine::Eval& ev, engine::VectorRef xd) const override;
  /// Exact: y = (u − u_prev)/T once primed (0 before); u_prev⁺ = u, primed⁺ = 1.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  bool discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  double period_;
  engine::InputPort in_;
  engine::OutputPort out_;
  engine::DiscreteSlot u_prev_, primed_;
};

}  // namespace blocks
