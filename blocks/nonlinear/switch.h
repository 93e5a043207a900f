#pragma once
/// Switch: passes in1 while in2 >= threshold, else in3 (Simulink's "u2 >= Threshold").
///
///   y = u1   if u2 >= threshold   (memory "pass_first" = 1)
///   y = u3   otherwise            (pass_first = 0)
///
/// in2 is a scalar or has the size of out (element-wise control); in3 is as in1 or a scalar.
///
/// Memory pass_first per control element (initially 0) changes only at major steps, from a
/// located crossing of the zero-crossing function u2 − threshold or else from u2 >= threshold,
/// so the solver never sees the switch inside a step. Scalars among in1/in3 are expanded.
/// out feeds through from in1 and in3; in2 acts through memory only.

#include <string>

#include "engine/model/block.h"

namespace blocks {

class Switch final : public engine::Block {
 public:
  /// threshold: finite.
  Switch(std::string id, double threshold);

  void infer_sizes(engine::SizeContext& ctx) const override;
  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;
  /// Slope 1 from the input the memory passes (in1 or in3), 0 from the others.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  /// The control exactly at the threshold: which input is passed.
  std::string nondifferentiable(const engine::Eval& ev) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  double threshold_;
  engine::InputPort u1_, u2_, u3_;
  engine::OutputPort out_;
  engine::ModeSlot pass_first_;
  engine::ZeroCrossingSlot control_;
};

}  // namespace blocks
