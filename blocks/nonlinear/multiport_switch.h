#pragma once
/// MultiportSwitch: passes the data input the control selects (Simulink's Multiport Switch,
/// one-based contiguous data ports).
///
///   y = u_(i+1),   i = round(u1) in 1..N        (in1 the control, in2..in(N+1) the data)
///
/// The control is rounded to the nearest integer (halves upward). Memory `selected` (the
/// index i) changes only at major steps, from located crossings of the zero-crossing functions
/// u1 − (h + 1/2), h = 0..N (the half-integer thresholds), or else from round(u1); so the
/// solver never sees the switch inside a step. A control that rounds outside 1..N at a major
/// step stops the run with an error naming the value and the range (the thresholds 1/2 and
/// N + 1/2 locate the instant). out feeds through from the data inputs; in1 acts through memory.

#include <string>
#include <vector>

#include "engine/model/block.h"

namespace blocks {

class MultiportSwitch final : public engine::Block {
 public:
  /// inputs: number of data inputs N >= 1.
  MultiportSwitch(std::string id, int inputs);

  void infer_sizes(engine::SizeContext& ctx) const override;
  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;
  /// Slope 1 from the data input the memory selects, 0 from the others and the control.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  int n_;
  engine::InputPort control_;
  std::vector<engine::InputPort> data_;
  engine::OutputPort out_;
  engine::ModeSlot selected_;
  engine::ZeroCrossingSlot thresholds_;
};

}  // namespace blocks
