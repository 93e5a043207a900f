#pragma once
/// Unwrap: removes the 2π jumps of a wrapped angle (continuous time), element-wise.
///
///   y = u + 2π (k − j),   j = round((u − u_last) / 2π)
///
/// Memory: k (integer turns, initially 0), u_last (the input at the last major step) and
/// `primed`. At each major step j is folded into k (k ← k − j) and u_last ← u, so at major
/// steps y = u + 2π k, k changing whenever the input jumped by more than π since the last
/// major step. Minor steps apply the same correction j relative to u_last, so the output stays
/// continuous inside a step that contains a wrap.
/// Assumption: the true change of the angle between two major steps is less than π (cap the
/// solver's max_step if the angle turns fast). At t0, y = u. update_major never reports a
/// change: the bookkeeping leaves y unchanged at the major step, so the solver is not
/// restarted. out feeds through from in.

#include <string>

#include "engine/model/block.h"

namespace blocks {

class Unwrap final : public engine::Block {
 public:
  explicit Unwrap(std::string id);

  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;
  /// Slope 1: the turns added are constant between wraps.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  engine::InputPort in_;
  engine::OutputPort out_;
  engine::ModeSlot turns_, u_last_, primed_;
};

}  // namespace blocks
