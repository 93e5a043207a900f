#pragma once
/// Step: `before` until t = time, `after` from then on.
///
///   y(t) = before  for t < time
///          after   for t >= time
///
/// Memory "stepped" (0/1, initially 0) is the only thing the output reads. It changes only at
/// major steps: at t0 it is set from t >= time; later when the zero crossing g = t − time
/// fires (the solver locates t = time), so no solver step ever sees the jump inside it.
/// No inputs, continuous sample time.

#include <string>

#include "engine/model/block.h"

namespace blocks {

class Step final : public engine::Block {
 public:
  /// No inputs and no states: the output is a function of time alone (nothing to write).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  /// time [s], before, after: finite.
  Step(std::string id, double time, double before, double after);

  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  double time_, before_, after_;
  engine::ModeSlot stepped_;
  engine::ZeroCrossingSlot at_time_;
};

}  // namespace blocks
