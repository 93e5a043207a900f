#pragma once
/// HitCrossing: flags the instant the input crosses a level, element-wise.
///
///   y = 1 at the major step where u − level crossed 0 in `direction`, else 0
///
/// The zero crossing u − level makes the solver stop at the crossing. Memory per element:
/// the side of the level at the last major step (edge rule of blocks/nonlinear/edge.h),
/// `hit` and the time `t_hit` of the last hit; the output is 1 only while t = t_hit, i.e. at
/// that major step (logged there), and 0 in every solver step around it. direction: "rising",
/// "falling" or "either". No feedthrough: y is read from memory.

#include <string>

#include "blocks/nonlinear/edge.h"
#include "engine/model/block.h"

namespace blocks {

class HitCrossing final : public engine::Block {
 public:
  /// level: finite.
  HitCrossing(std::string id, double level, EdgeDirection direction);

  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;
  /// The output reads memory and time alone: slope 0 (nothing to write).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  double level_;
  EdgeDirection direction_;
  engine::InputPort in_;
  engine::ModeSlot side_, hit_, t_hit_;
  engine::ZeroCrossingSlot crossing_;
};

}  // namespace blocks
